// `repose presets`: the presets a scene can pick, their settings, and what the built-in preset
// study measured for each (with each axial-boundary model it was run with), so that a user
// chooses on numbers.
#include <cmath>
#include <cstdio>

#include "commands.hpp"
#include "scene/presets.hpp"
#include "run/preset_report.hpp"

namespace repose {

int presets_command(const PresetsOptions& o) {
    nlohmann::json study = measured_presets_study();  // a copy: a key missing from a hand-edited file reads as null
    nlohmann::json out = nlohmann::json::array();
    for (const auto& p : presets()) {
        nlohmann::json entry = {{"name", p.name},
                                {"summary", p.summary},
                                {"settings", preset_settings_json(p)},
                                {"default", p.name == kDefaultPreset},
                                {"measured", nlohmann::json::object()}};
        if (study.is_object())
            for (auto it = study["entries"].begin(); it != study["entries"].end(); ++it)
                if (it.value().value("preset", "") == p.name) entry["measured"][it.key()] = it.value();
        out.push_back(entry);
    }
    if (o.json) {
        std::printf("%s\n",
                    nlohmann::json({{"presets", out},
                                    {"study", study.is_object() ? study["made_by"] : nlohmann::json(nullptr)},
                                    {"reference", study.is_object() ? study["reference"] : nlohmann::json(nullptr)}})
                        .dump(2)
                        .c_str());
        return 0;
    }
    for (const auto& e : out) {
        std::printf("%s%s: %s\n", e["name"].get<std::string>().c_str(), e["default"].get<bool>() ? " (default)" : "",
                    e["summary"].get<std::string>().c_str());
        for (auto s = e["settings"].begin(); s != e["settings"].end(); ++s)
            std::printf("    %s = %s\n", s.key().c_str(), s.value().dump().c_str());
        for (auto m = e["measured"].begin(); m != e["measured"].end(); ++m) {
            const auto& v = m.value();
            std::printf("  measured as \"%s\" (%s boundary, %s runs, cost %.3f x the reference's):\n", m.key().c_str(),
                        v.value("axial_boundary", "?").c_str(), v["runs"].dump().c_str(),
                        v.contains("relative_cost") ? v["relative_cost"].get<double>() : NAN);
            for (auto q = v["errors"].begin(); q != v["errors"].end(); ++q) {
                if (!q.value().is_object()) {
                    std::printf("    %-17s not measured\n", q.key().c_str());
                    continue;
                }
                const nlohmann::json& runs = q.value().value("runs", nlohmann::json(nullptr));
                const std::string from = runs.is_number() && runs != v["runs"]
                                             ? "  (from " + runs.dump() + " of " + v["runs"].dump() + " runs)"
                                             : "";
                std::printf("    %-17s bias %+.2f +- %.2f%s%s\n", q.key().c_str(), q.value()["bias"].get<double>(),
                            q.value()["err"].get<double>(),
                            q.value().value("pareto", false) ? "  (on the Pareto front)" : "", from.c_str());
            }
        }
    }
    if (study.is_object()) {
        const auto& sc = study["reference"]["scene"];
        std::printf(
            "\nmeasured by %s against its reference (%s), on R = %.3g m, d = %.3g m, %.3g rpm, L = %.3g m, k_n = %s "
            "N/m;\n"
            "errors at another size, speed or material may differ.\n",
            study["made_by"].get<std::string>().c_str(), study["reference"]["settings"].dump().c_str(),
            sc["radius_m"].get<double>(), sc["diameter_m"].get<double>(), sc["omega_rpm"].get<double>(),
            sc["length_m"].get<double>(), sc["stiffness_n_m"].dump().c_str());
    } else {
        std::printf("\nno preset study is built into this program (data/presets/measured.json)\n");
    }
    return 0;
}

}  // namespace repose

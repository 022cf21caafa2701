#include "preset_report.hpp"

#include <cmath>
#include <string>

#include "scene/presets.hpp"
#include "scene/scene_json.hpp"

namespace repose {

namespace {

const char* boundary_of(const Scene& s) { return axial_boundary_name(s.drum); }

}  // namespace

const nlohmann::json& measured_presets_study() {
    static const nlohmann::json study =
        *measured_presets_text() ? nlohmann::json::parse(measured_presets_text()) : nlohmann::json();
    return study;
}

nlohmann::json preset_json(const Scene& scene) {
    const Preset& preset = find_preset(scene.preset);
    const nlohmann::json resolved = scene_to_json(scene);
    const nlohmann::json settings = preset_settings_json(preset);
    nlohmann::json overridden = nlohmann::json::array();
    for (auto it = settings.begin(); it != settings.end(); ++it) {
        const nlohmann::json* v = find_path(resolved, it.key());
        if (!v || !json_values_match(*v, it.value()))
            overridden.push_back(
                {{"key", it.key()}, {"preset_value", it.value()}, {"scene_value", v ? *v : nlohmann::json(nullptr)}});
    }
    nlohmann::json out = {{"name", preset.name},
                          {"summary", preset.summary},
                          {"settings", settings},
                          {"overridden_by_scene", overridden}};

    nlohmann::json measured = nullptr;
    std::string note;
    nlohmann::json study = measured_presets_study();  // a copy: a key missing from a hand-edited file reads as null
    if (study.is_null()) {
        note = "no preset study is built into this program (data/presets/measured.json was missing at build time)";
    } else {
        for (auto it = study["entries"].begin(); it != study["entries"].end(); ++it) {
            const nlohmann::json& e = it.value();
            if (e.value("preset", "") != preset.name || e.value("axial_boundary", "") != boundary_of(scene)) continue;
            bool same = true;
            for (auto s = settings.begin(); s != settings.end(); ++s)
                same = same && e["settings"].contains(s.key()) && json_values_match(e["settings"][s.key()], s.value());
            if (!same) {
                note = "data/presets/measured.json measured other settings for \"" + preset.name +
                       "\" than this build's preset: rerun configs/figures/presets_small.json";
                continue;
            }
            measured = {
                {"study", study["made_by"]},
                {"study_revision", study["git_revision"]},
                {"entry", it.key()},
                {"study_scene", study["reference"]["scene"]},
                {"reference_settings", study["reference"]["settings"]},
                {"runs", e["runs"]},
                {"relative_cost", e.value("relative_cost", nlohmann::json(nullptr))},
                {"errors", e["errors"]},
                {"what", study["what"]},
                {"scale_note",
                 "measured on the study's small drum; the error at another drum size, speed or material may differ: "
                 "data/studies/tradeoff/ measured fast and balanced once each on the paper's drum, where fast reads "
                 "the end cap steeper (docs/presets-and-accuracy.md)"}};
            note.clear();
            break;
        }
        if (measured.is_null() && note.empty())
            note = std::string("the preset study did not measure \"") + preset.name + "\" with a " +
                   boundary_of(scene) + " axial boundary";
    }
    if (!overridden.empty() && !measured.is_null())
        measured["override_note"] =
            "this scene sets some of the preset's keys itself; the measured error is for the preset's values";
    out["measured"] = measured;
    if (!note.empty()) out["measured_note"] = note;
    return out;
}

nlohmann::json model_json(const Scene& scene) {
    return {{"axial_boundary", boundary_of(scene)},
            {"chosen_by",
             scene.drum.auto_choice.empty() ? "the scene (drum.axial_boundary)" : "auto: " + scene.drum.auto_choice},
            {"length_m", scene.drum.length_m},
            {"stands_for_length_m",
             scene.drum.requested_length_m > 0 ? scene.drum.requested_length_m : scene.drum.length_m}};
}

void print_preset_and_model(const nlohmann::json& preset, const nlohmann::json& model, std::FILE* out) {
    std::fprintf(out, "repose: preset %s (%s)\n", preset["name"].get<std::string>().c_str(),
                 preset["summary"].get<std::string>().c_str());
    for (const auto& o : preset["overridden_by_scene"])
        std::fprintf(out, "repose:   the scene sets %s = %s itself (preset: %s)\n", o["key"].get<std::string>().c_str(),
                     o["scene_value"].dump().c_str(), o["preset_value"].dump().c_str());
    const nlohmann::json& m = preset["measured"];
    if (m.is_object()) {
        std::string line;
        for (auto it = m["errors"].begin(); it != m["errors"].end(); ++it) {
            if (!it.value().is_object()) continue;
            char buf[96];
            std::snprintf(buf, sizeof buf, "%s%s %+.2f +- %.2f", line.empty() ? "" : ", ", it.key().c_str(),
                          it.value()["bias"].get<double>(), it.value()["err"].get<double>());
            line += buf;
        }
        std::fprintf(out,
                     "repose:   measured%s (%s, %s runs, its small drum) against its reference: %s; cost %.2f x the "
                     "reference's\n",
                     preset["overridden_by_scene"].empty() ? "" : " for the preset's own values",
                     m["study"].get<std::string>().c_str(), m["runs"].dump().c_str(), line.c_str(),
                     m["relative_cost"].is_number() ? m["relative_cost"].get<double>() : NAN);
    } else if (preset.contains("measured_note")) {
        std::fprintf(out, "repose:   not measured: %s\n", preset["measured_note"].get<std::string>().c_str());
    }
    std::fprintf(out, "repose: drum modelled as %s (%s), L = %.4g m standing for %.4g m\n",
                 model["axial_boundary"].get<std::string>().c_str(), model["chosen_by"].get<std::string>().c_str(),
                 model["length_m"].get<double>(), model["stands_for_length_m"].get<double>());
}

}  // namespace repose

#include "presets.hpp"

#include "json_reader.hpp"

namespace repose {

// A ladder of cost, about 1 : 4 : 10 in steps per grain (steps per contact x revolutions
// simulated); what each costs and how far each lands from a long reference is measured, not
// assumed: data/presets/measured.json, made by configs/figures/presets_small.json.
const std::vector<Preset>& presets() {
    static const std::vector<Preset> list = {
        {"fast",
         "t_c/10, 0.5 revolution of transient, 1 revolution averaged: a first look",
         {{"time.steps_per_contact", 10, "time.dt_s"},
          {"phases.transient_rev", 0.5, ""},
          {"phases.measure_rev", 1, ""}},
         {{"analysis.target_error_deg", 0.5, ""}, {"analysis.target_error_zeta_rel", 0.3, ""}}},
        {"balanced",
         "t_c/20, 1 revolution of transient, 2 revolutions averaged: the default",
         {{"time.steps_per_contact", 20, "time.dt_s"}, {"phases.transient_rev", 1, ""}, {"phases.measure_rev", 2, ""}},
         {{"analysis.target_error_deg", 0.3, ""}, {"analysis.target_error_zeta_rel", 0.2, ""}}},
        {"accurate",
         "t_c/30, 1 revolution of transient, 4 revolutions averaged: figures for a paper",
         {{"time.steps_per_contact", 30, "time.dt_s"}, {"phases.transient_rev", 1, ""}, {"phases.measure_rev", 4, ""}},
         {{"analysis.target_error_deg", 0.15, ""}, {"analysis.target_error_zeta_rel", 0.1, ""}}},
    };
    return list;
}

const Preset& find_preset(const std::string& name) {
    std::string names;
    for (const auto& p : presets()) {
        if (p.name == name) return p;
        names += (names.empty() ? "\"" : ", \"") + p.name + "\"";
    }
    throw ConfigError("preset = \"" + name + "\": expected one of " + names);
}

std::string apply_preset(nlohmann::json& document) {
    if (!document.is_object()) return kDefaultPreset;
    std::string name = kDefaultPreset;
    if (document.contains("preset")) {
        if (!document["preset"].is_string())
            throw ConfigError("preset = " + describe_value(document["preset"]) + ": expected a preset name (a string)");
        name = document["preset"].get<std::string>();
    }
    const Preset& preset = find_preset(name);
    auto apply = [&](const std::vector<PresetSetting>& settings) {
        for (const auto& s : settings)
            if (!find_path(document, s.path) && (s.unless.empty() || !find_path(document, s.unless)))
                set_path(document, s.path, s.value);
    };
    apply(preset.settings);
    const nlohmann::json* length = find_path(document, "phases.length");
    if (length && *length == "accuracy") apply(preset.accuracy_targets);
    return preset.name;
}

nlohmann::json preset_settings_json(const Preset& preset) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& s : preset.settings) j[s.path] = s.value;
    return j;
}

}  // namespace repose

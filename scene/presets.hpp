// Named bundles of the numerical knobs that trade speed against accuracy (dt as a fraction of
// the contact time, the transient, the averaging window). A scene picks one with
// "preset": "fast" | "balanced" | "accurate" (default "balanced"); a key the scene sets itself
// always wins over its preset. Presets never touch the material (k_n, restitution, friction)
// or the geometry: those are the user's physics, not numerics. Each preset's error and cost,
// measured against a long reference by configs/figures/presets_small.json, is kept in
// data/presets/measured.json and printed in result.json.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace repose {

struct PresetSetting {
    std::string path;  // scene key path, e.g. "phases.measure_rev"
    nlohmann::json value;
    std::string unless;  // not applied when the scene sets this key (an exclusive alternative)
};

struct Preset {
    std::string name;
    std::string summary;
    std::vector<PresetSetting> settings;
    // The errors the preset asks of a run whose length is accuracy-driven (phases.length
    // "accuracy"), applied only there: a fixed-length run keeps exactly `settings`.
    std::vector<PresetSetting> accuracy_targets;
};

const std::vector<Preset>& presets();
const Preset& find_preset(const std::string& name);  // throws ConfigError naming the key "preset"
inline constexpr const char* kDefaultPreset = "balanced";

// Fills in the settings of the document's preset (key "preset", default "balanced") that the
// document does not set, and returns the preset's name.
std::string apply_preset(nlohmann::json& document);

// The preset's settings as a JSON object {"time.steps_per_contact": 20, ...}.
nlohmann::json preset_settings_json(const Preset& preset);

}  // namespace repose

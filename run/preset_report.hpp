// result.json's "preset" block (the preset a scene ran with, the keys it overrode, and what the
// preset study measured for it: data/presets/measured.json, built in) and its "model" block
// (how the drum's axial boundary was chosen).
#pragma once
#include <cstdio>
#include <nlohmann/json.hpp>

#include "scene/scene.hpp"

namespace repose {

nlohmann::json preset_json(const Scene& scene);
nlohmann::json model_json(const Scene& scene);
void print_preset_and_model(const nlohmann::json& preset, const nlohmann::json& model, std::FILE* out);

// The built-in copy of data/presets/measured.json (generated/presets_measured.cpp); "" when the
// repository had none at build time.
const char* measured_presets_text();
// That copy parsed (once); null when there is none.
const nlohmann::json& measured_presets_study();

}  // namespace repose

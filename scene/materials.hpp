// Named materials a scene can ask for with "material": "NAME": the grains' size and density
// and the contact parameters of a real material, as measured or calibrated (data/materials/
// NAME.json, built into the program). A key the scene sets itself wins over its material,
// as over its preset; the resolved scene echoes the material's name and every value, so it
// reads back to itself. A material is physics (what a calibration fits); a preset is
// numerics (engine/presets.hpp).
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace repose {

struct Material {
    std::string name, summary, source;
    nlohmann::json values;  // {"grains": {...}, "contact": {...}}
};

const std::vector<Material>& materials();
const Material& find_material(const std::string& name);  // throws ConfigError naming the key "material"

// Fills in the material's values (key "material") that the document does not set, and
// returns the material's name ("" when the document names none).
std::string apply_material(nlohmann::json& document);

}  // namespace repose

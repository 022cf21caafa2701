// JSON scene <-> Scene. Parsing checks everything before any work starts.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "json_reader.hpp"
#include "scene.hpp"

namespace repose {

Scene parse_scene(const nlohmann::json& document);
// The scene document as written plus the overrides (what a checkpoint keeps), checked.
nlohmann::json load_scene_document(const std::string& path, const std::vector<std::string>& overrides = {});
// "a.b.c=VALUE" -> ("a.b.c", VALUE as JSON, or a bare string); throws ConfigError.
std::pair<std::string, nlohmann::json> parse_assignment(const std::string& assignment);
// Applies "a.b.c=VALUE" (VALUE is JSON, or a bare string) to a document; throws ConfigError.
void apply_override(nlohmann::json& document, const std::string& assignment);
// "caps", "periodic" or "mirror": the axial boundary as modelled.
const char* axial_boundary_name(const DrumSpec& drum);
// The fully resolved scene (every default filled in), as result.json echoes it.
nlohmann::json scene_to_json(const Scene& scene);
// A stable 64-bit hash (FNV-1a) of the canonical JSON text, as 16 hex digits.
std::string hash_hex(const std::string& text);
std::string scene_hash(const Scene& scene);

}  // namespace repose

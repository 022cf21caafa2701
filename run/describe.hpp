// What the engine derived from a scene's targets, as JSON (result.json "derived") and as
// the lines the commands print before they run.
#pragma once
#include <cstdio>
#include <nlohmann/json.hpp>

#include "engine/engine.hpp"

namespace repose {

nlohmann::json derived_json(const Engine& engine);
void print_constants(const Engine& engine, std::FILE* out);

}  // namespace repose

// What a run directory holds, for the commands that read one (measure, render, video):
// its snapshots in time order and the scene it was run with.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace repose {

// A run directory's snapshots/*.vtp in order, or the one file `path` names; throws naming
// the path when there are none.
std::vector<std::string> snapshot_files(const std::string& path);
// The "scene" object of the run's result.json; {} when `path` is a file or has no result.
nlohmann::json run_scene(const std::string& path);

}  // namespace repose

// A figure set's or a calibration's cache is trusted only as far as it can be checked: a
// result.json is used when it has the shape `repose run` writes and describes the scene its
// cache entry was planned for. Anything else is set aside and run again, with the reason.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace repose {

// Why `result` (a parsed result.json) cannot stand for a run of `job_document` (the scene
// the plan would run there), or "" when it can: its shape, its numbers (finite, in range,
// of the right type: result_values_problem), and its scene. The scene check compares every number,
// string and flag the job's scene sets (after parsing: defaults and units resolved), apart
// from what a run resolves itself (zeros that mean "derive it", the bed's path, the settle
// time of a run from a settled bed) and the name.
std::string cached_result_problem(const nlohmann::json& result, const nlohmann::json& job_document);

// Reads a result.json (size and nesting capped) and checks it as above, and against its own
// checksum and those of the files beside it that it lists: "" when usable.
std::string cached_result_file_problem(const std::string& path, const nlohmann::json& job_document);

}  // namespace repose

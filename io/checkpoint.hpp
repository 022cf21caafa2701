// Checkpoints: the engine's state and the run's cursor in one file, written atomically
// (a temporary file renamed over the last good one), so a run killed at any moment keeps
// a checkpoint it can continue from bit-identically (`repose run --resume DIR`).
// Layout: "REPOSECK", a format version, a JSON header (the scene document, its hash, the
// cursor, the git revision), then the engine's scalars and arrays as raw little-endian
// doubles and 32-bit integers, each array preceded by its length, and (format 2) a CRC-32
// of all of it, so that a damaged file is reported as damaged rather than resumed.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "engine/engine.hpp"
#include "engine/run_phases.hpp"

namespace repose {

struct Checkpoint {
    nlohmann::json header;
    EngineState engine;
};

void write_checkpoint(const std::string& path, const nlohmann::json& header, const EngineState& engine);
Checkpoint read_checkpoint(const std::string& path);  // throws naming the file and the fault

nlohmann::json cursor_to_json(const RunCursor& cursor);
RunCursor cursor_from_json(const nlohmann::json& j);

}  // namespace repose

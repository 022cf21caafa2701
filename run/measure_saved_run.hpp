// `repose measure` as library code (run/measure_saved_run.cpp).
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/measure_window.hpp"

namespace repose {

struct MeasureRequest {
    std::string path;                              // a run directory or one snapshot .vtp
    double slice_width_m = 0, chord_fraction = 0;  // 0: from the run's scene, or derived
    RevolutionWindow window;                       // which snapshots (default: all)
};

// The angles (result.json's keys, plus source, window, scene and analysis; in_progress for a
// checkpoint's). Throws std::runtime_error for what cannot be measured, saying why.
nlohmann::json measure_saved_run(const MeasureRequest& request);

}  // namespace repose

// What a preset study measured, in the form `repose run` prints in result.json: for each sweep
// of a figure set whose tradeoff figures average each sweep over seeds, its preset, its
// boundary model, its knobs, its cost relative to the reference and its error in each quantity.
// The set's report writes it as DIR/measured_presets.json; data/presets/measured.json is the
// copy built into the program (CMakeLists.txt).
#pragma once
#include <nlohmann/json.hpp>

#include "report/report_input.hpp"

namespace repose {

// null when no figure of the set is a tradeoff figure with average_each_sweep.
nlohmann::json measured_presets(const ReportInput& in);

}  // namespace repose

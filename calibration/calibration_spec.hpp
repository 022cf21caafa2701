// A calibration file: a base scene, free parameters with bounds, measured targets at stated
// conditions, a budget and the preset the evaluations run at. Parsing checks all of it, and
// every scene it implies (each parameter at its bounds, each target's conditions), before
// anything runs; every error names the key, the value and what was expected (ConfigError).
//
//   {
//     "name": "my-powder",
//     "base_scene": "../examples/quickstart.json",        or "scene": {...}
//     "set": {"phases.measure_rev": 2},                    overrides for every evaluation
//     "preset": "fast",                                    the evaluations' numerical preset
//     "parameters": [
//       {"key": "contact.friction_pp", "min": 0.05, "max": 0.6, "start": 0.2, "step": 0.05}
//     ],
//     "targets": [
//       {"quantity": "theta_middle_deg", "at": {"drum.omega_rpm": 20}, "value": 35.0, "error": 0.5},
//       {"csv": "measured.csv", "quantity": "theta_middle_deg",
//        "columns": {"drum.omega_rpm": "x", "value": "y", "error": "y_err_low"},
//        "rows": {"series": "experiment_MRI"}, "range": {"x": [8, 40]}, "error": 0.5}
//     ],
//     "budget": {"evaluations": 20, "core_hours": 12}
//   }
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "calibration/response_surface_search.hpp"
#include "calibration/target_quantities.hpp"

namespace repose {

struct CalibrationTarget {
    const TargetQuantity* quantity = nullptr;
    nlohmann::json at = nlohmann::json::object();  // scene key path -> value
    Measured measured;                             // the value to match and its error
    std::string origin;                            // "targets[1] (data.csv line 12)"
};

// Targets measured at the same conditions run as one point (one scene per evaluation).
struct ConditionGroup {
    nlohmann::json at = nlohmann::json::object();
    std::vector<std::size_t> targets;  // indices into CalibrationSpec::targets
    std::vector<std::string> needs;    // analysis.needs for its runs
    std::string label;                 // "drum.omega_rpm = 20"
};

struct CalibrationSpec {
    std::string name, source;
    nlohmann::json base;  // the base scene document, with "set" and the preset applied
    nlohmann::json set = nlohmann::json::object();
    std::string preset;  // "" : the scene's own
    std::vector<FreeParameter> parameters;
    std::vector<CalibrationTarget> targets;
    std::vector<ConditionGroup> groups;
    SearchSettings search;
};

CalibrationSpec parse_calibration(const nlohmann::json& document, const std::string& source,
                                  const std::string& base_dir);
CalibrationSpec load_calibration(const std::string& path);

// The scene of one evaluation at one condition group: the base, the group's conditions and
// needs, then the parameters.
nlohmann::json evaluation_scene(const CalibrationSpec& spec, const ConditionGroup& group,
                                const std::vector<double>& theta);

}  // namespace repose

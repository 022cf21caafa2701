// What a calibration target can be: a quantity that result.json measures, with the
// analysis.needs entries that make a run measure it (so the cheapest drum model that does
// is chosen for it: a periodic slab for a middle angle, half a drum for an end cap).
// A new target quantity is one entry in kQuantities (target_quantities.cpp).
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "calibration/response_surface_search.hpp"
#include "results/run_result.hpp"

namespace repose {

struct TargetQuantity {
    const char* name;  // as a calibration file names it, e.g. "theta_middle_deg"
    const char* unit;
    const char* description;
    std::vector<const char*> needs;  // analysis.needs entries
    // value and error out of a run's result (not ok: the run did not measure it)
    Measured (*read)(const RunResult& result);
};

const std::vector<TargetQuantity>& target_quantities();
// nullptr for an unknown name.
const TargetQuantity* find_target_quantity(const std::string& name);
std::string target_quantity_names();  // "theta_middle_deg, theta_endcap_deg, ..."

}  // namespace repose

// From a figure set to the runs it needs: every sweep value becomes a point (a scene), each
// checked by the scene parser and keyed by the hash of its fully resolved scene and the
// code revision. Points that differ only in Omega or in what is measured share one settled
// bed, itself a run with its own key.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scene/scene.hpp"
#include "figures/figure_set.hpp"

namespace repose {

struct PlannedBed {
    std::string key;
    nlohmann::json document;   // a scene that only settles
    double cost_estimate = 0;  // particle-steps
};

struct PlannedPoint {
    std::string label;                // "omega: drum.omega_rpm = 20"
    std::vector<std::string> sweeps;  // every sweep that asked for it
    std::string origin;               // where the figure set asks for it, for error messages
    nlohmann::json parameters;        // the swept values, by key path
    nlohmann::json document;          // the scene to run (fill.from_bed is added when it shares a bed)
    nlohmann::json resolved;          // scene_to_json of the parsed scene
    Scene scene;
    std::string key;  // the cache key of its result
    int bed = -1;     // index into Plan::beds, -1: it settles nothing shared
    double particles_estimate = 0, simulated_s = 0, cost_estimate = 0;
};

struct Plan {
    std::vector<PlannedPoint> points;
    std::vector<PlannedBed> beds;
};

// `revision` goes into every key, so a new build of the code never reuses old results.
// check_fill: also fill each drum once to refuse grains that do not fit (the fuzz target
// turns it off; a fuzzed diameter can ask for billions of grains).
constexpr std::size_t kMaxPoints = 10000;
Plan plan_points(const FigureSet& set, const std::string& revision, bool check_fill = true);

// The points a figure draws (its sweeps, then its "at" filter), as indices into plan.points.
std::vector<std::size_t> figure_points(const FigureSpec& figure, const Plan& plan);

// A value of the resolved scene by key path ("drum.omega_rpm"), or the derived "d/R" and
// "|g|"; null when absent.
nlohmann::json scene_value(const PlannedPoint& point, const std::string& path);

}  // namespace repose

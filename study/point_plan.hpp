// From a study (a figure set's sweeps, or a calibration's built in code) to the runs it needs:
// every sweep value becomes a point (a scene), each checked by the scene parser and keyed by
// the hash of its fully resolved scene and the code revision. Points that differ only in Omega
// or in what is measured share one settled bed, itself a run with its own key.
#pragma once
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "scene/scene.hpp"

namespace repose {

struct SweepSpec {
    std::string name;
    nlohmann::json set = nlohmann::json::object();  // "key.path" -> value, for this sweep's points
    std::vector<std::pair<std::string, std::vector<nlohmann::json>>> vary;  // "key.path" -> values
    bool zip = false;  // "combine": "zip" pairs the lists element by element; "product" (default) crosses them
};

// What a study runs: a base scene, overrides for every point, and the sweeps over it.
struct StudySpec {
    std::string name;
    nlohmann::json base;  // the base scene document
    nlohmann::json set = nlohmann::json::object();
    std::vector<SweepSpec> sweeps;
};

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
// `amend`, between the sweeps and the keys: what the points' readers need of them beyond the
// sweeps (a figure set's image figures add renders), then reparse_point on each it changes.
constexpr std::size_t kMaxPoints = 10000;
Plan plan_study(const StudySpec& study, const std::string& revision, bool check_fill = true,
                const std::function<void(Plan&)>& amend = {});
// After an amendment of point.document: its scene parsed and echoed again (throws
// ConfigError naming `where`).
void reparse_point(PlannedPoint& point, const std::string& where);

// The points of some sweeps (all when empty) whose scene values match `at`, as indices into
// plan.points.
std::vector<std::size_t> select_points(const std::vector<std::string>& sweeps, const nlohmann::json& at,
                                       const Plan& plan);

// A value of the resolved scene by key path ("drum.omega_rpm"), or the derived "d/R" and
// "|g|"; null when absent.
nlohmann::json scene_value(const PlannedPoint& point, const std::string& path);

}  // namespace repose

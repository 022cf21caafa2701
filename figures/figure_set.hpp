// A figure set: one JSON file that names a base scene, sweeps over scene parameters and
// the figures to draw from the results. Parsing checks all of it, every point's scene
// included, before anything runs; every error names the key, the value and what was
// expected (ConfigError).
//
//   {
//     "name": "quick",
//     "base_scene": "../examples/quickstart.json",      or "scene": { ...inline scene... }
//     "set": {"phases.measure_rev": 2},                  overrides for every point
//     "sweeps": [
//       {"name": "omega", "vary": {"drum.omega_rpm": [10, 20, 30]}},
//       {"name": "size", "vary": {"grains.diameter_m": [0.002, 0.003], "drum.radius_m": [0.015, 0.02]},
//        "combine": "product", "set": {"drum.omega_rpm": 20}}
//     ],
//     "figures": [
//       {"id": "theta_omega", "kind": "theta_omega", "sweep": "omega"},
//       {"id": "images", "kind": "images", "sweep": "omega", "at": {"drum.omega_rpm": 20}, "views": ["endcap"]}
//     ]
//   }
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "figures/figure_kind.hpp"
#include "study/point_plan.hpp"

namespace repose {

struct FigureSpec {
    std::string id;                                // file stem of the figure
    const FigureKind* kind = nullptr;              // figures/figure_kind.hpp: what it draws and how
    std::string title;                             // empty: the kind's title
    std::vector<std::string> sweeps;               // the points it draws; empty: every point
    nlohmann::json at = nlohmann::json::object();  // keep only points whose parameters match
    bool paper = true;                             // overlay the paper's points (data/paper/)
    bool theory = true;                            // overlay theory and fit curves
    std::vector<std::string> views;                // images: which views (endcap, middle, 3d, profile)
    std::string reference;                         // tradeoff: the sweep whose one point is the accurate reference
    std::string reference_result;  // tradeoff, instead: a kept reference run's result.json (path as resolved)
    // tradeoff: entries measured outside the set (repose measure --window-rev on a kept run's
    // snapshots), knob -> result files (paths as resolved)
    std::vector<std::pair<std::string, std::vector<std::string>>> kept_results;
    std::string quantity;             // tradeoff: theta_middle, theta_endcap, delta_theta or zeta
    bool average_each_sweep = false;  // tradeoff: one entry per sweep, the mean over its runs (seeds)
    // zeta figures: the sweep whose periodic slabs give Theta_inf, so that zeta comes from
    // the profile fitted with Theta_inf anchored there (analysis/anchored_profile_fit.hpp):
    // each point is paired with the slab of the same physics.
    std::string theta_inf_from;
};

// One point of a set, picked by a sweep and an optional "at" filter (as a figure picks).
struct PointSelection {
    std::string sweep;
    nlohmann::json at = nlohmann::json::object();
};

// A shortcut's bias, measured inside the set (report/shortcut_bias.hpp): where a cheaper
// model stands in for the full one (a periodic slab, a shortened half drum, softened
// contacts, fewer revolutions), one point with the shortcut and one without it (a point of
// the set, or a kept run's result.json), and the sweeps whose points take the shortcut.
struct ShortcutSpec {
    std::string name;      // what the shortcut is, in the report's words
    std::string quantity;  // theta_endcap, theta_middle, theta_inf, delta_theta, zeta or zeta_anchored
    // The reference's own quantity when it differs: "theta_inf" for a slab's middle angle
    // measured against the full model's fitted plateau, "zeta" for a zeta_anchored shortcut
    // measured against the full model's free fit (both the paper's way); empty: quantity.
    std::string reference_quantity;
    PointSelection shortcut, reference;
    std::string reference_result;     // instead of reference: a kept run's result.json (path as resolved)
    PointSelection anchor;            // zeta_anchored: the slab whose middle angle anchors the fits
    PointSelection reference_anchor;  // zeta_anchored: the reference's own slab (empty sweep: anchor)
    // Scene keys that pair several shortcut points each with its reference point (the same
    // values of every key); empty: the shortcut and the reference are one point each.
    std::vector<std::string> match;
    std::vector<std::string> affects;  // sweeps whose points take the shortcut
};

// Repeats (report/repeat_scatter.hpp): one scene under several seeds, whose scatter tests the
// runs' own error bars.
struct RepeatSpec {
    std::string name;                 // what is repeated, in the report's words
    std::string quantity;             // theta_endcap, theta_middle, theta_inf, delta_theta or zeta
    std::vector<std::string> sweeps;  // the sweeps whose points are the seeds
};

// A figure set is a study (its base scene, overrides and sweeps: what runs) and the figures,
// shortcuts and repeats drawn from its points.
struct FigureSet : StudySpec {
    std::string source;  // the file it was read from ("" when built in code)
    std::vector<FigureSpec> figures;
    std::vector<ShortcutSpec> shortcuts;
    std::vector<RepeatSpec> repeats;
    int chart_width_px = 960, chart_height_px = 640;
    int image_width_px = 960, image_height_px = 540;
};

// Reads and checks the document's own keys (the sweeps' scenes are checked by plan_points).
// `base_dir` resolves a relative base_scene path.
FigureSet parse_figure_set(const nlohmann::json& document, const std::string& source, const std::string& base_dir);
FigureSet load_figure_set(const std::string& path);
// A path as written in a config, resolved against the config's own directory.
std::string relative_to(const std::string& base_dir, const std::string& written);

}  // namespace repose

// `repose bench` as library code: one bed size's rotating phase, timed, as the JSON object
// the command prints (particle-steps per second, bytes per grain, the force kernel, ...).
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace repose {

struct BenchSettings {
    std::vector<long> grains;   // empty: the two fixed scenes, 3,500 and 29,000
    double particle_steps = 0;  // > 0: each size runs this many particle-steps (steps = this / grains), not `steps`
    int threads = 1;
    long steps = 2000;
    std::string cache_dir;
    std::string export_lammps;  // write the bed and the contact constants for LAMMPS here
    bool unsettled = false;     // time the freshly filled lattice (no settling, no cache): for memory at scale
    bool tiled = false;         // the bed: copies of one settled periodic slab along the axis (any size, settled once)
    // Diagnostics of what a size's cost comes from (docs/performance.md):
    long warm_steps = 0;        // untimed steps first (the drum turning: a bed that has started to flow)
    int mirrored_copies = 1;    // step this many copies of the bed in turn, mirrored in x and/or z (1, 2 or 4)
    bool evict_caches = false;  // flush the engines' arrays from every cache level before each timed step
    bool quiet = false;         // no progress lines on stderr (settling a bed)
};

// Settles (or takes from the cache) the bed of `grains` grains and times its rotating phase.
nlohmann::json bench_one(long grains, const BenchSettings& settings);

}  // namespace repose

// What a run will cost before anything is allocated: grains (from the fill's volume, not by
// filling), the time step, steps, snapshots and their bytes, memory. `repose run` prints it
// and refuses runs that cannot finish or would flood the disk or the memory; figure sets and
// calibrations plan with it.
#pragma once
#include <string>

#include "scene.hpp"

namespace repose {

struct RunEstimate {
    double grains = 0;  // the explicit list, or fill fraction x packing x drum volume / grain volume
    double dt_s = 0;
    double steps = 0;           // settle (at most) + transient + measure (expected)
    double snapshots = 0;       // of the measure phase
    double snapshot_bytes = 0;  // on disk, when output.snapshots
    double memory_bytes = 0;    // the engine's arrays and neighbour list
    // The rotating phases' revolutions: fixed, or for an accuracy-driven run (phases.length
    // "accuracy") what the noise model below expects for its targets, between floor and
    // ceiling; steps_max and snapshots_max are at the ceilings (what the limits check).
    double transient_rev = 0, measure_rev = 0;
    double steps_max = 0, snapshots_max = 0;
};

// The revolutions of averaging an accuracy-driven measurement is expected to need for its
// targets, before the floor and ceiling: the largest over the needed angles of
// (sigma / target)^2, with the block error after one revolution modelled as
//   sigma_middle = 17.3 (d/R)^1.35 / sqrt(middle slices),  sigma_endcap = 11.7 (d/R)^1.13 deg,
// fitted to the 365 (middle) and 70 (end cap) kept results in data/studies/ (2026-12-25; a
// single result lies within a factor 1.3 of it at one standard deviation, so the estimate of
// the revolutions within a factor 1.7). Zeta's target is not modelled.
double expected_measure_rev(const Scene& scene);

// Limits past which a run is refused unless the user asks for it (`repose run --unlimited`).
// Stated here so that the docs and the messages quote one set of numbers.
struct RunLimits {
    double max_grains = 2e7;  // about 8 GB of engine state
    double max_steps = 1e10;  // a thousand core-hours for a thousand grains
    double max_snapshots = 1e5;
    double max_snapshot_bytes = 1e11;  // 100 GB
};

// Throws ConfigError (from the contact constants) for scenes the integrator cannot honour.
RunEstimate estimate_run(const Scene& scene);

// Throws ConfigError naming the key and the number when the run is past `limits` (unless
// `unlimited`), or cannot be simulated or measured at all whatever the limits: more memory
// than the machine has (80 % of it), a snapshot interval below the time step, a drum wall
// that moves more than a tenth of the smallest grain in one step, an analysis with no
// snapshot to measure.
void check_run_limits(const Scene& scene, const RunEstimate& estimate, bool unlimited, const RunLimits& limits = {});

// "2.1e+05 grains, dt = 1.5e-05 s, 3.3e+06 steps, 30 snapshots (120 MB), 90 MB of memory"
std::string estimate_text(const Scene& scene, const RunEstimate& estimate);

}  // namespace repose

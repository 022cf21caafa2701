#include "run_estimate.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/contact_constants.hpp"
#include "engine/units.hpp"
#include "json_reader.hpp"
#include "engine/run_phases.hpp"

namespace repose {

namespace {

// Per grain: 5 vectors and 2 scalars of state, an id, about 8 neighbour entries, the cell
// list and one force buffer per extra thread: 400 bytes is an upper figure measured on the
// paper's drum (Engine::bytes() / N = 310).
constexpr double kBytesPerGrain = 400;
// A snapshot: position, velocity (3 doubles each), diameter, id, vertex cell: 72 bytes a grain
// before zlib, which takes about a quarter off; the upper figure is used.
constexpr double kSnapshotBytesPerGrain = 72;

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
}

std::string bytes_text(double b) {
    const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB"};
    int k = 0;
    while (b >= 1000 && k < 5) {
        b /= 1000;
        ++k;
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g %s", b, units[k]);
    return buf;
}

double physical_memory_bytes() {
    const long pages = ::sysconf(_SC_PHYS_PAGES), size = ::sysconf(_SC_PAGE_SIZE);
    return pages > 0 && size > 0 ? double(pages) * double(size) : 0.0;
}

}  // namespace

RunEstimate estimate_run(const Scene& scene) {
    RunEstimate e;
    const double d = scene.grains.diameter_m, R = scene.drum.radius_m, L = scene.drum.length_m;
    e.grains = scene.explicit_particles()
                   ? double(scene.particles.size())
                   : scene.fill.fraction * scene.fill.packing_fraction * kPi * R * R * L / (kPi / 6 * d * d * d);
    e.dt_s = derive_contact_constants(scene, scene.grains.min_diameter_m(), d, scene.grains.max_diameter_m()).dt_s;
    const double rev = revolution_s(scene.drum.omega_rpm);
    const double settle = scene.fill.from_bed.empty() ? scene.phases.settle_max_s : 0.0;
    e.steps = (settle + (scene.phases.transient_rev + scene.phases.measure_rev) * rev) / e.dt_s;
    const double interval = scene.output.snapshot_interval_s > 0 ? scene.output.snapshot_interval_s : rev / 10;
    e.snapshots = std::floor(scene.phases.measure_rev * rev / std::max(interval, e.dt_s) + 1e-9) + 1;
    if (scene.phases.measure_rev <= 0) e.snapshots = 0;
    e.snapshot_bytes = scene.output.snapshots ? e.snapshots * e.grains * kSnapshotBytesPerGrain : 0.0;
    e.memory_bytes = e.grains * kBytesPerGrain;
    return e;
}

void check_run_limits(const Scene& scene, const RunEstimate& e, bool unlimited, const RunLimits& limits) {
    const std::string overridable = " (repose run --unlimited runs it anyway)";
    const double memory = physical_memory_bytes();
    if (memory > 0 && e.memory_bytes > 0.8 * memory)
        throw ConfigError("about " + number(e.grains) + " grains need about " + bytes_text(e.memory_bytes) +
                          " of memory; this machine has " + bytes_text(memory));
    if (!unlimited && e.grains > limits.max_grains)
        throw ConfigError("about " + number(e.grains) + " grains (drum.radius_m = " + number(scene.drum.radius_m) +
                          ", drum.length_m = " + number(scene.drum.length_m) +
                          ", grains.diameter_m = " + number(scene.grains.diameter_m) + "): expected at most " +
                          number(limits.max_grains) + overridable);
    // Whatever the limits: what cannot be simulated or measured.
    const double interval = scene.output.snapshot_interval_s;
    if (interval > 0 && interval < e.dt_s && scene.phases.measure_rev > 0)
        throw ConfigError("output.snapshot_interval_s = " + number(interval) + " is shorter than the time step dt = " +
                          number(e.dt_s) + " s: expected at least one step between snapshots");
    const double wall_step_m = rad_s_from_rpm(std::abs(scene.drum.omega_rpm)) * scene.drum.radius_m * e.dt_s;
    if (wall_step_m > 0.1 * scene.grains.min_diameter_m())
        throw ConfigError("drum.omega_rpm = " + number(scene.drum.omega_rpm) + ": the drum wall moves " +
                          number(wall_step_m / scene.grains.min_diameter_m()) +
                          " of the smallest grain's diameter in one step (dt = " + number(e.dt_s) +
                          " s); expected at most 0.1, where a contact still sees the wall pass");
    if (scene.analysis.enabled && e.snapshots < 1)
        throw ConfigError(
            "phases.measure_rev = " + number(scene.phases.measure_rev) +
            ": the analysis has no snapshot to measure; expected a measurement of at least one snapshot interval");
    if (unlimited) return;
    if (e.steps > limits.max_steps)
        throw ConfigError("about " + number(e.steps) + " steps of dt = " + number(e.dt_s) + " s (" +
                          number(e.steps * e.grains / 1e7 / 3600) +
                          " core-hours at 1e7 particle-steps/s): expected at most " + number(limits.max_steps) +
                          " steps; a stiffer contact or a longer run than intended?" + overridable);
    if (scene.output.snapshots && e.snapshots > limits.max_snapshots)
        throw ConfigError("output.snapshot_interval_s = " + number(interval) + " makes about " + number(e.snapshots) +
                          " snapshots: expected at most " + number(limits.max_snapshots) + overridable);
    if (e.snapshot_bytes > limits.max_snapshot_bytes)
        throw ConfigError("the snapshots would take about " + bytes_text(e.snapshot_bytes) +
                          " of disk: expected at most " + bytes_text(limits.max_snapshot_bytes) +
                          " (output.snapshots = false keeps none)" + overridable);
}

std::string estimate_text(const Scene& scene, const RunEstimate& e) {
    std::string s = "about " + number(e.grains) + " grains, dt = " + number(e.dt_s) + " s, about " + number(e.steps) +
                    " steps, " + number(e.snapshots) + " snapshots";
    if (scene.output.snapshots) s += " (about " + bytes_text(e.snapshot_bytes) + " on disk)";
    return s + ", about " + bytes_text(e.memory_bytes) + " of memory";
}

}  // namespace repose

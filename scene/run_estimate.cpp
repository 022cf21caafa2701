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

double expected_measure_rev(const Scene& scene) {
    const AnalysisSpec& a = scene.analysis;
    const double d = scene.grains.diameter_m, R = scene.drum.radius_m, L = scene.drum.length_m;
    const double width = a.slice_width_m > 0 ? a.slice_width_m : 2 * d;
    const double slices = std::max(1.0, std::floor(L / width));
    const double middle_slices = scene.drum.periodic_axis ? slices : std::min(3.0, slices);
    const double target = a.target_error_deg;
    if (!(target > 0)) return 0.0;
    const double sigma_middle = 17.3 * std::pow(d / R, 1.35) / std::sqrt(middle_slices);
    const double sigma_endcap = 11.7 * std::pow(d / R, 1.13);
    double rev = 0;
    if (a.needs_theta_middle || a.needs_profile) rev = std::max(rev, std::pow(sigma_middle / target, 2));
    if (!scene.drum.periodic_axis && (a.needs_theta_endcap || a.needs_profile || a.needs_both_caps))
        rev = std::max(
            rev, std::pow(sigma_endcap / (a.target_error_endcap_deg > 0 ? a.target_error_endcap_deg : target), 2));
    return rev;
}

RunEstimate estimate_run(const Scene& scene) {
    RunEstimate e;
    const double d = scene.grains.diameter_m, R = scene.drum.radius_m, L = scene.drum.length_m;
    e.grains = scene.explicit_particles()
                   ? double(scene.particles.size())
                   : scene.fill.fraction * scene.fill.packing_fraction * kPi * R * R * L / (kPi / 6 * d * d * d);
    e.dt_s = derive_contact_constants(scene, scene.grains.min_diameter_m(), d, scene.grains.max_diameter_m()).dt_s;
    const double rev = revolution_s(scene.drum.omega_rpm);
    const double settle = scene.fill.from_bed.empty() ? scene.phases.settle_max_s : 0.0;
    const PhaseSpec& p = scene.phases;
    e.transient_rev = p.transient_rev, e.measure_rev = p.measure_rev;
    double transient_max = p.transient_rev, measure_max = p.measure_rev;
    if (p.accuracy_driven()) {
        // The transient is expected to end at half a revolution (the stationarity rule's
        // typical point on the stopping-rule study's slabs), within its floor and ceiling.
        e.transient_rev = std::clamp(0.5, p.transient_rev, p.transient_max_rev);
        e.measure_rev = std::clamp(expected_measure_rev(scene), p.measure_rev, p.measure_max_rev);
        transient_max = p.transient_max_rev, measure_max = p.measure_max_rev;
    }
    e.steps = (settle + (e.transient_rev + e.measure_rev) * rev) / e.dt_s;
    e.steps_max = (settle + (transient_max + measure_max) * rev) / e.dt_s;
    const double interval = scene.output.snapshot_interval_s > 0 ? scene.output.snapshot_interval_s : rev / 10;
    auto snapshots = [&](double measure_rev) {
        return measure_rev <= 0 ? 0.0 : std::floor(measure_rev * rev / std::max(interval, e.dt_s) + 1e-9) + 1;
    };
    e.snapshots = snapshots(e.measure_rev);
    e.snapshots_max = snapshots(measure_max);
    e.snapshot_bytes = scene.output.snapshots ? e.snapshots_max * e.grains * kSnapshotBytesPerGrain : 0.0;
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
    if (e.steps_max > limits.max_steps)
        throw ConfigError("about " + number(e.steps_max) + " steps of dt = " + number(e.dt_s) + " s (" +
                          number(e.steps_max * e.grains / 1e7 / 3600) +
                          " core-hours at 1e7 particle-steps/s): expected at most " + number(limits.max_steps) +
                          " steps; a stiffer contact or a longer run than intended?" + overridable);
    if (scene.output.snapshots && e.snapshots_max > limits.max_snapshots)
        throw ConfigError("output.snapshot_interval_s = " + number(interval) + " makes about " +
                          number(e.snapshots_max) + " snapshots: expected at most " + number(limits.max_snapshots) +
                          overridable);
    if (e.snapshot_bytes > limits.max_snapshot_bytes)
        throw ConfigError("the snapshots would take about " + bytes_text(e.snapshot_bytes) +
                          " of disk: expected at most " + bytes_text(limits.max_snapshot_bytes) +
                          " (output.snapshots = false keeps none)" + overridable);
}

std::string estimate_text(const Scene& scene, const RunEstimate& e) {
    std::string s = "about " + number(e.grains) + " grains, dt = " + number(e.dt_s) + " s, about " + number(e.steps) +
                    " steps, " + number(e.snapshots) + " snapshots";
    if (scene.output.snapshots) s += " (at most " + bytes_text(e.snapshot_bytes) + " on disk)";
    if (scene.phases.accuracy_driven()) {
        char buf[320];
        std::snprintf(buf, sizeof buf,
                      " (accuracy-driven: expected %.3g + %.3g revolutions for +- %.3g deg, at most %.3g + %.3g, "
                      "%s steps)",
                      e.transient_rev, e.measure_rev, scene.analysis.target_error_deg, scene.phases.transient_max_rev,
                      scene.phases.measure_max_rev, number(e.steps_max).c_str());
        s += buf;
    }
    return s + ", about " + bytes_text(e.memory_bytes) + " of memory";
}

}  // namespace repose

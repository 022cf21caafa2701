#include "run_phases.hpp"

#include <chrono>
#include <cmath>

#include "fill.hpp"

namespace repose {

namespace {
constexpr double kPi = 3.14159265358979323846;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct PhaseTimer {
    PhaseCost cost;
    Clock::time_point t0 = Clock::now(), last_report = Clock::now();
    std::uint64_t step0;
    double sim0;
    PhaseTimer(const char* name, const Engine& e) : step0(e.steps()), sim0(e.time_s()) { cost.name = name; }
    void report(const Engine& e, double duration, const std::function<void(const Progress&)>& progress) {
        if (!progress) return;
        auto now = Clock::now();
        if (std::chrono::duration<double>(now - last_report).count() < 0.5) return;
        last_report = now;
        double wall = seconds_since(t0);
        double done = e.time_s() - sim0;
        double sps = wall > 0 ? double(e.steps() - step0) / wall : 0.0;
        double eta = done > 0 ? wall * (duration - done) / done : 0.0;
        progress({cost.name.c_str(), done, duration, sps, eta});
    }
    PhaseCost finish(const Engine& e) {
        cost.wall_seconds = seconds_since(t0);
        cost.simulated_s = e.time_s() - sim0;
        cost.steps = e.steps() - step0;
        return cost;
    }
};
}  // namespace

bool settle_bed(Engine& engine, double max_s, double threshold, const std::function<void(const Progress&)>& progress) {
    engine.set_omega(0.0);
    PhaseTimer timer("settle", engine);
    const auto check_every = std::uint64_t(std::max(1.0, std::round(1e-3 / engine.dt())));  // every simulated ms
    double peak = 0.0;
    while (engine.time_s() - timer.sim0 < max_s) {
        engine.step();
        if ((engine.steps() - timer.step0) % check_every != 0) continue;
        double rms = engine.rms_speed_m_s();
        peak = std::max(peak, rms);
        if (peak > 2.0 * threshold && rms < threshold) return true;
        timer.report(engine, max_s, progress);
    }
    return false;
}

double revolution_s(double omega_rpm) { return omega_rpm != 0.0 ? 60.0 / std::abs(omega_rpm) : 1.0; }

RunReport run_phases(Engine& engine, const std::vector<SnapshotObserver*>& observers,
                     const std::function<void(const Progress&)>& progress) {
    const Scene& scene = engine.scene();
    RunReport report;
    const double dt = engine.dt();

    if (scene.phases.settle_max_s > 0.0 && norm(scene.gravity_m_s2) > 0.0) {
        report.settle_ran = true;
        PhaseTimer timer("settle", engine);
        report.settled = settle_bed(engine, scene.phases.settle_max_s, scene.phases.settle_rms_speed_m_s, progress);
        report.settle_rms_speed_m_s = engine.rms_speed_m_s();
        report.phases.push_back(timer.finish(engine));
        report.settled_bed = engine.snapshot("settle");
        report.fill_level = measure_fill_level(report.settled_bed, engine.mean_diameter_m());
    } else if (!scene.explicit_particles()) {
        report.fill_level = measure_fill_level(engine.snapshot("start"), engine.mean_diameter_m());
    }

    const double omega = scene.drum.omega_rpm * 2.0 * kPi / 60.0;
    const double rev = revolution_s(scene.drum.omega_rpm);
    engine.set_omega(omega);
    // Spins for `duration`, calling `before_step` ahead of each step and once at the end.
    auto spin = [&](const char* name, double duration, const std::function<void()>& before_step) {
        PhaseTimer timer(name, engine);
        const auto steps = std::uint64_t(std::llround(duration / dt));
        for (std::uint64_t k = 0; k <= steps; ++k) {
            if (before_step) before_step();
            if (k == steps) break;
            engine.step();
            if ((k & 255) == 0) timer.report(engine, duration, progress);
        }
        report.phases.push_back(timer.finish(engine));
    };
    spin("transient", scene.phases.transient_rev * rev, nullptr);
    engine.reset_overlap_record();
    double next_snapshot = engine.time_s();
    spin("measure", scene.phases.measure_rev * rev, [&] {
        if (observers.empty() || engine.time_s() < next_snapshot - 0.5 * dt) return;
        Snapshot s = engine.snapshot("measure");
        for (auto* o : observers) o->on_snapshot(s);
        ++report.snapshots;
        next_snapshot += scene.output.snapshot_interval_s;
    });
    std::uint64_t rotating_steps = 0;
    double rotating_wall = 0;
    for (const auto& p : report.phases)
        if (p.name != "settle") {
            rotating_steps += p.steps;
            rotating_wall += p.wall_seconds;
        }
    for (auto* o : observers) o->on_finish();
    if (rotating_wall > 0)
        report.particle_steps_per_second = double(rotating_steps) * double(engine.size()) / rotating_wall;
    return report;
}

}  // namespace repose

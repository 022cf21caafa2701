#include "run_phases.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>

#include "fill.hpp"
#include "config_error.hpp"
#include "units.hpp"

namespace repose {

namespace {
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
double clock_s() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }
}  // namespace

double process_cpu_s() {
    timespec ts{};
    if (::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts) != 0) return NAN;
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

namespace {

struct PhaseTimer {
    PhaseCost cost;
    Clock::time_point t0 = Clock::now(), last_report = Clock::now();
    double cpu0 = process_cpu_s();
    std::uint64_t step0;
    double sim0;
    PhaseTimer(const char* name, const Engine& e, RunCursor& cur) : step0(e.steps()), sim0(e.time_s()) {
        cost.name = name;
        cur.phase_taken_up_s = clock_s();
        cur.phase_taken_up_cpu_s = cpu0;
    }
    // `phase_start_s`: when the phase began, before any resume; the rate is this session's.
    void report(const Engine& e, double phase_start_s, double duration,
                const std::function<void(const Progress&)>& progress, bool at_most = false) {
        if (!progress) return;
        auto now = Clock::now();
        if (std::chrono::duration<double>(now - last_report).count() < 0.5) return;
        last_report = now;
        const double wall = seconds_since(t0);
        const double done = e.time_s() - phase_start_s, done_here = e.time_s() - sim0;
        const double sps = wall > 0 ? double(e.steps() - step0) / wall : 0.0;
        const double eta = done_here > 0 ? wall * (duration - done) / done_here : 0.0;
        progress({cost.name.c_str(), done, duration, sps, eta, at_most});
    }
    PhaseCost finish(const Engine& e) {
        cost.wall_seconds = seconds_since(t0);
        cost.cpu_seconds = process_cpu_s() - cpu0;
        cost.simulated_s = e.time_s() - sim0;
        cost.steps = e.steps() - step0;
        return cost;
    }
};
}  // namespace

void check_cursor(const RunCursor& c, const Engine& engine, double snapshot_interval_s) {
    auto refuse = [](const std::string& what) { throw ConfigError("checkpoint: the run's cursor " + what); };
    const double t = engine.time_s(), dt = engine.constants().dt_s;
    if (c.phase_cpu_s < 0 || std::isinf(c.phase_cpu_s)) refuse("holds a negative or infinite CPU time");
    for (double v : {c.phase_start_s, c.phase_wall_s, c.settle_peak_rms_m_s, c.next_snapshot_s,
                     c.report.settle_rms_speed_m_s, c.report.fill_level})
        if (!std::isfinite(v) || v < 0) refuse("holds a negative or non-finite number");
    if (c.phase_start_s > t + dt) refuse("starts its phase after the engine's time");
    // Each step of a phase advances the clock by dt: the step count must fit the time.
    const double phase_time = double(c.phase_step) * dt;
    if (std::abs(phase_time - (t - c.phase_start_s)) > 1e-9 * t + 2 * dt)
        refuse("counts " + std::to_string(c.phase_step) + " steps in a phase of " +
               std::to_string(t - c.phase_start_s) + " s");
    const double interval = snapshot_interval_s;
    if (c.phase == RunCursor::measure &&
        (c.next_snapshot_s < t - interval - dt || c.next_snapshot_s > t + interval + dt))
        refuse("schedules the next snapshot at " + std::to_string(c.next_snapshot_s) +
               " s, not within a snapshot interval of " + std::to_string(t) + " s");
    if (c.report.phases.size() > 3 || c.report.phases.size() > std::size_t(c.phase))
        refuse("lists more finished phases than it has run");
    for (const auto& p : c.report.phases)
        if (!std::isfinite(p.wall_seconds) || p.wall_seconds < 0 || p.cpu_seconds < 0 || std::isinf(p.cpu_seconds) ||
            !std::isfinite(p.simulated_s) || p.simulated_s < 0 || p.simulated_s > t + dt)
            refuse("holds an impossible phase record (" + p.name + ")");
}

double phase_wall_so_far_s(const RunCursor& cursor) {
    if (cursor.phase_taken_up_s == 0) return cursor.phase_wall_s;  // no process is working on it now
    return cursor.phase_wall_s + (clock_s() - cursor.phase_taken_up_s);
}

double phase_cpu_so_far_s(const RunCursor& cursor) {
    if (cursor.phase_taken_up_s == 0) return cursor.phase_cpu_s;
    return cursor.phase_cpu_s + (process_cpu_s() - cursor.phase_taken_up_cpu_s);
}

double revolution_s(double omega_rpm) { return omega_rpm != 0.0 ? 60.0 / std::abs(omega_rpm) : 1.0; }

double default_snapshot_interval_s(double omega_rpm) { return revolution_s(omega_rpm) / 10.0; }

namespace {

// A phase's bookkeeping: entering it, finishing it into the report, and a stop that keeps the
// wall time spent so far with the cursor.
struct PhaseSteps {
    Engine& engine;
    const RunHooks& hooks;
    RunCursor& cur;
    bool stop_here() const { return hooks.at_boundary && hooks.at_boundary(cur); }
    void enter(int phase) {
        cur.phase = phase;
        cur.phase_step = 0;
        cur.phase_start_s = engine.time_s();
        cur.phase_wall_s = 0;
        cur.phase_cpu_s = 0;
        cur.phase_taken_up_s = 0;
    }
    void finish(PhaseTimer& timer) {
        PhaseCost c = timer.finish(engine);
        c.wall_seconds += cur.phase_wall_s;
        c.cpu_seconds += cur.phase_cpu_s;
        c.steps = cur.phase_step;
        c.simulated_s = engine.time_s() - cur.phase_start_s;
        cur.report.phases.push_back(c);
    }
    void interrupted(PhaseTimer& timer) {
        const PhaseCost here = timer.finish(engine);
        cur.phase_wall_s += here.wall_seconds;
        cur.phase_cpu_s += here.cpu_seconds;
        cur.phase_taken_up_s = 0;
        cur.report.interrupted = true;
    }
};

// The settle phase (the bed falls and comes to rest at Omega = 0), or, where a run starts
// from a bed, the bed's fill level; false when stopped.
bool settle_phase(PhaseSteps& phase) {
    Engine& engine = phase.engine;
    RunCursor& cur = phase.cur;
    RunReport& report = cur.report;
    const RunHooks& hooks = phase.hooks;
    const PhysicsScene& scene = engine.scene();
    const double dt = engine.dt();

    const bool settle = scene.phases.settle_max_s > 0.0 && norm(scene.gravity_m_s2) > 0.0;
    if (settle) {
        report.settle_ran = true;
        engine.set_omega(0.0);
        PhaseTimer timer("settle", engine, cur);
        const auto check_every = std::uint64_t(std::max(1.0, std::round(1e-3 / dt)));  // every simulated ms
        const double threshold = settle_rms_threshold_m_s(scene, engine.mean_diameter_m());
        while (engine.time_s() - cur.phase_start_s < scene.phases.settle_max_s) {
            if (phase.stop_here()) {
                phase.interrupted(timer);
                return false;
            }
            engine.step();
            ++cur.phase_step;
            if (cur.phase_step % check_every != 0) continue;
            const double rms = engine.rms_speed_m_s();
            cur.settle_peak_rms_m_s = std::max(cur.settle_peak_rms_m_s, rms);
            if (cur.settle_peak_rms_m_s > 2.0 * threshold && rms < threshold) {
                report.settled = true;
                break;
            }
            timer.report(engine, cur.phase_start_s, scene.phases.settle_max_s, hooks.progress);
        }
        report.settle_rms_speed_m_s = engine.rms_speed_m_s();
        phase.finish(timer);
        const Snapshot bed = engine.snapshot("settle");
        report.fill_level = measure_fill_level(bed, engine.mean_diameter_m());
        if (hooks.on_settled) hooks.on_settled(bed);
    } else if (!scene.explicit_particles()) {
        report.fill_level = measure_fill_level(engine.snapshot("start"), engine.mean_diameter_m());
    }
    phase.enter(RunCursor::transient);
    return true;
}

// A rotating phase's length: fixed, or (accuracy-driven) between a floor and a ceiling.
struct PhaseLength {
    double floor_s = 0, ceiling_s = 0;
    bool driven = false;
};

PhaseLength phase_length(double rev_floor, double rev_ceiling, double rev_s) {
    if (rev_ceiling > 0) return {rev_floor * rev_s, std::max(rev_floor, rev_ceiling) * rev_s, true};
    return {rev_floor * rev_s, rev_floor * rev_s, false};
}

// Spins the phase the cursor is in for its length, calling `publish` ahead of each step and
// once at the end (it returns whether it published a snapshot). A driven phase ends at the
// first snapshot past its floor that RunHooks::phase_done accepts, else at its ceiling.
// False when stopped.
bool spin(PhaseSteps& phase, const char* name, const PhaseLength& length, const std::function<bool()>& publish) {
    Engine& engine = phase.engine;
    RunCursor& cur = phase.cur;
    const RunHooks& hooks = phase.hooks;
    const double dt = engine.dt();
    PhaseTimer timer(name, engine, cur);
    const auto steps = std::uint64_t(std::llround(length.ceiling_s / dt));
    const auto floor_steps = std::uint64_t(std::llround(length.floor_s / dt));
    std::string ended = length.driven ? "ceiling" : "length", why;
    for (; cur.phase_step <= steps; ++cur.phase_step) {
        if (cur.phase_step < steps && phase.stop_here()) {
            phase.interrupted(timer);
            return false;
        }
        const bool published = publish && publish();
        if (published && length.driven && cur.phase_step >= floor_steps && hooks.phase_done) {
            const bool done = hooks.phase_done(cur.phase, why);
            if (done) {
                ended = cur.phase == RunCursor::transient ? "stationary" : "target";
                break;
            }
        }
        if (cur.phase_step == steps) break;
        engine.step();
        if ((cur.phase_step & 255) == 0)
            timer.report(engine, cur.phase_start_s, length.ceiling_s, hooks.progress, length.driven);
    }
    phase.finish(timer);
    cur.report.phases.back().ended = ended;
    cur.report.phases.back().ended_why = why;
    return true;
}

// The rotating phases' speed, and the observers' end.
void finish_run(Engine& engine, const std::vector<SnapshotObserver*>& observers, RunReport& report) {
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
}

}  // namespace

RunReport run_phases(Engine& engine, const std::vector<SnapshotObserver*>& observers, const RunHooks& hooks,
                     RunCursor& cur, double snapshot_interval_s) {
    const PhysicsScene& scene = engine.scene();
    RunReport& report = cur.report;
    const double dt = engine.dt();
    PhaseSteps phase{engine, hooks, cur};
    if (cur.phase == RunCursor::settle && !settle_phase(phase)) return report;

    const double omega = rad_s_from_rpm(scene.drum.omega_rpm);
    const double rev = revolution_s(scene.drum.omega_rpm);
    engine.set_omega(omega);
    if (cur.phase == RunCursor::transient && cur.phase_step == 0) cur.next_snapshot_s = engine.time_s();
    if (cur.phase == RunCursor::transient) {
        // At least 50 snapshots a revolution: the stationarity rule decides on 16 or more, so a
        // coarse measurement interval does not hold the transient for most of a revolution.
        const double interval = std::min(snapshot_interval_s, rev / 50);
        auto publish = [&] {
            if (!hooks.on_transient_snapshot || engine.time_s() < cur.next_snapshot_s - 0.5 * dt) return false;
            hooks.on_transient_snapshot(engine.snapshot("transient"));
            cur.next_snapshot_s += interval;
            return true;
        };
        const PhaseLength length = phase_length(scene.phases.transient_rev, scene.phases.transient_max_rev, rev);
        if (!spin(phase, "transient", length, length.driven ? publish : std::function<bool()>())) return report;
        engine.reset_overlap_record();
        phase.enter(RunCursor::measure);
        cur.next_snapshot_s = engine.time_s();
    }
    if (cur.phase == RunCursor::measure) {
        auto publish = [&] {
            if (observers.empty() || engine.time_s() < cur.next_snapshot_s - 0.5 * dt) return false;
            Snapshot s = engine.snapshot("measure");
            for (auto* o : observers) o->on_snapshot(s);
            ++report.snapshots;
            cur.next_snapshot_s += snapshot_interval_s;
            return true;
        };
        const PhaseLength length = phase_length(scene.phases.measure_rev, scene.phases.measure_max_rev, rev);
        if (!spin(phase, "measure", length, publish)) return report;
        phase.enter(RunCursor::done);
    }
    finish_run(engine, observers, report);
    return report;
}

RunReport run_phases(Engine& engine, const std::vector<SnapshotObserver*>& observers,
                     const std::function<void(const Progress&)>& progress, double snapshot_interval_s) {
    RunCursor cursor;
    RunHooks hooks;
    hooks.progress = progress;
    return run_phases(
        engine, observers, hooks, cursor,
        snapshot_interval_s > 0 ? snapshot_interval_s : default_snapshot_interval_s(engine.scene().drum.omega_rpm));
}

}  // namespace repose

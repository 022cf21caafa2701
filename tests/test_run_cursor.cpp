// The run cursor a checkpoint saves: a run killed after a checkpoint and resumed must
// still count the wall time and the CPU time that every process spent on it (result.json's
// cost), and a phase a process sleeps through costs wall time but no CPU time.
#include <catch2/catch.hpp>

#include <chrono>
#include <thread>

#include "engine/run_phases.hpp"
#include "helpers.hpp"
#include "io/checkpoint.hpp"

using namespace repose;
using repose::test::explicit_scene;
using repose::test::grain;

TEST_CASE("a checkpoint written mid-phase carries the wall seconds the phase has used so far", "[unit]") {
    Engine e(explicit_scene(nlohmann::json::array({grain({0, 0, 0.05}, {0, 0, 0}, 0.002)}),
                            {{"phases", {{"settle_max_s", 0}, {"transient_rev", 0.05}, {"measure_rev", 0}}}}));
    REQUIRE(std::llround(0.05 / e.dt()) > 40);
    constexpr double pause_s = 0.15, spin_s = 0.1;
    nlohmann::json saved;
    RunHooks hooks;
    hooks.at_boundary = [&](const RunCursor& c) {
        if (c.phase != RunCursor::transient) return false;
        if (c.phase_step == 10) std::this_thread::sleep_for(std::chrono::duration<double>(pause_s));
        if (c.phase_step == 15) {  // busy for spin_s of CPU time
            const double until = process_cpu_s() + spin_s;
            while (process_cpu_s() < until) {}
        }
        if (c.phase_step == 20) saved = cursor_to_json(c);  // as a periodic checkpoint would
        return false;
    };
    RunCursor cursor;
    run_phases(e, {}, hooks, cursor, default_snapshot_interval_s(e.scene().drum.omega_rpm));
    REQUIRE(saved.is_object());
    const double saved_wall_s = saved.at("phase_wall_s").get<double>();
    INFO("phase_wall_s saved at step 20 of the transient: " << saved_wall_s << " s, after a " << pause_s << " s pause");
    CHECK(saved_wall_s >= pause_s);
    CHECK(saved_wall_s < pause_s + 5.0);
    const double saved_cpu_s = saved.at("phase_cpu_s").get<double>();
    INFO("phase_cpu_s saved then: " << saved_cpu_s << " s, after " << spin_s << " s of CPU");
    CHECK(saved_cpu_s >= spin_s);
    CHECK(saved_cpu_s < saved_wall_s - 0.5 * pause_s);  // the sleep is not CPU time
    // Read back (as --resume does) and saved again before the phase is taken up: unchanged.
    const RunCursor resumed = cursor_from_json(saved);
    CHECK(phase_wall_so_far_s(resumed) == saved_wall_s);
    CHECK(phase_cpu_so_far_s(resumed) == saved_cpu_s);
    // The finished phase reports at least the pause too.
    REQUIRE(!cursor.report.phases.empty());
    CHECK(cursor.report.phases[0].name == "transient");
    CHECK(cursor.report.phases[0].wall_seconds >= pause_s);
    CHECK(cursor.report.phases[0].cpu_seconds >= spin_s);
    CHECK(cursor.report.phases[0].cpu_seconds < cursor.report.phases[0].wall_seconds - 0.5 * pause_s);
}

TEST_CASE("a checkpoint from before CPU time was counted resumes with it unknown, not zero", "[unit]") {
    Engine e(explicit_scene(nlohmann::json::array({grain({0, 0, 0.05}, {0, 0, 0}, 0.002)}),
                            {{"phases", {{"settle_max_s", 0}, {"transient_rev", 0.05}, {"measure_rev", 0}}}}));
    nlohmann::json saved;
    RunHooks hooks;
    hooks.at_boundary = [&](const RunCursor& c) {
        if (c.phase == RunCursor::transient && c.phase_step == 20) saved = cursor_to_json(c);
        return saved.is_object();  // stop there
    };
    RunCursor cursor;
    run_phases(e, {}, hooks, cursor, default_snapshot_interval_s(e.scene().drum.omega_rpm));
    REQUIRE(saved.is_object());
    saved.erase("phase_cpu_s");  // as an older build wrote it
    RunCursor old = cursor_from_json(saved);
    CHECK(std::isnan(phase_cpu_so_far_s(old)));
    // Finished by this build, the phase's CPU time stays unknown rather than counting only this
    // process's share.
    hooks.at_boundary = nullptr;
    run_phases(e, {}, hooks, old, default_snapshot_interval_s(e.scene().drum.omega_rpm));
    REQUIRE(!old.report.phases.empty());
    CHECK(std::isnan(old.report.phases[0].cpu_seconds));
    CHECK(old.report.phases[0].wall_seconds > 0);
}

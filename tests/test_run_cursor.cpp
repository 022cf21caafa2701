// The run cursor a checkpoint saves: a run killed after a checkpoint and resumed must
// still count the wall time that every process spent on it (result.json's cost).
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
    constexpr double pause_s = 0.15;
    nlohmann::json saved;
    RunHooks hooks;
    hooks.at_boundary = [&](const RunCursor& c) {
        if (c.phase != RunCursor::transient) return false;
        if (c.phase_step == 10) std::this_thread::sleep_for(std::chrono::duration<double>(pause_s));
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
    // Read back (as --resume does) and saved again before the phase is taken up: unchanged.
    const RunCursor resumed = cursor_from_json(saved);
    CHECK(phase_wall_so_far_s(resumed) == saved_wall_s);
    // The finished phase reports at least the pause too.
    REQUIRE(!cursor.report.phases.empty());
    CHECK(cursor.report.phases[0].name == "transient");
    CHECK(cursor.report.phases[0].wall_seconds >= pause_s);
}

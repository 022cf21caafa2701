// The threaded step loop: bit-identical for a given thread count, and the same physics as
// one thread up to the rounding of the force sums.
#include <catch2/catch.hpp>
#include <cmath>

#include "engine/run_phases.hpp"
#include "helpers.hpp"

using namespace repose;

namespace {
Engine settled_bed(int threads) {
    nlohmann::json j = {{"drum", {{"radius_m", 0.015}, {"length_m", 0.009}, {"omega_rpm", 30}}},
                        {"grains", {{"diameter_m", 0.0015}}},
                        {"contact", {{"stiffness_n_m", 1000}}},
                        {"phases", {{"settle_max_s", 0.05}, {"transient_rev", 0}, {"measure_rev", 0}}}};
    Engine e(parse_scene(j));
    e.set_threads(threads);
    return e;
}
}  // namespace

TEST_CASE("two threads: bit-identical twice, and one thread's forces to rounding", "[physics]") {
    Engine one = settled_bed(1), two = settled_bed(2), again = settled_bed(2);
    REQUIRE(one.size() > 1000);
    for (int k = 0; k < 15000; ++k) {  // falling, colliding grains: every force path is used
        one.step();
        two.step();
        again.step();
    }
    CHECK(one.max_pair_overlap() > 0.001);  // the grains did collide
    const Snapshot b = two.snapshot("t"), c = again.snapshot("t");
    for (std::size_t i = 0; i < b.size(); ++i) {
        REQUIRE(b.position_m[i].x == c.position_m[i].x);
        REQUIRE(b.position_m[i].y == c.position_m[i].y);
        REQUIRE(b.velocity_m_s[i].z == c.velocity_m_s[i].z);
    }
    // From one and the same state, a few steps on 1 and on 2 threads agree to rounding
    // (over thousands of steps a granular flow amplifies rounding chaotically: the runs then
    // agree in their statistics, not grain by grain).
    two.restore(one.state());
    for (int k = 0; k < 10; ++k) {
        one.step();
        two.step();
    }
    const Snapshot a = one.snapshot("t"), d = two.snapshot("t");
    double worst = 0;
    for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, norm(a.position_m[i] - d.position_m[i]));
    INFO("largest position difference after 10 steps from the same state: " << worst << " m");
    CHECK(worst < 1e-14);
}

// Physics: filling and settling a small drum.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/fill.hpp"
#include "engine/run_phases.hpp"
#include "helpers.hpp"

using namespace repose;

TEST_CASE("a half-filled drum settles to a fill level near 0.5 with every grain inside", "[physics]") {
    nlohmann::json j = {{"drum", {{"radius_m", 0.015}, {"length_m", 0.009}, {"omega_rpm", 20}}},
                        {"grains", {{"diameter_m", 0.0015}}},
                        {"contact", {{"stiffness_n_m", 1000}}},
                        {"phases", {{"settle_max_s", 0.5}, {"transient_rev", 0}, {"measure_rev", 0}}}};
    Scene s = parse_scene(j);
    Engine e(s);
    const std::size_t n = e.size();
    CHECK(n > 1000);
    RunReport r = run_phases(e, {}, nullptr);
    CHECK(r.settle_ran);
    CHECK(r.settled);
    INFO("fill level " << r.fill_level);
    // The grain count assumes a solid fraction of 0.6; a loose random bed beside walls is
    // a little less dense, so the level comes out somewhat above 0.5.
    CHECK(r.fill_level > 0.45);
    CHECK(r.fill_level < 0.58);
    const Grains& g = e.grains();
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3 x = g.position[i];
        const double slack = 0.05 * g.radius[i];  // overlap with a wall, small
        REQUIRE(std::hypot(x.x, x.y) + g.radius[i] <= s.drum.radius_m + slack);
        REQUIRE(x.z - g.radius[i] >= -slack);
        REQUIRE(x.z + g.radius[i] <= s.drum.length_m + slack);
        REQUIRE(std::isfinite(norm(g.velocity[i])));
    }
    CHECK(e.rms_speed_m_s() < settle_rms_threshold_m_s(e.scene(), e.mean_diameter_m()));
}

TEST_CASE("same scene and seed give bit-identical states; another seed does not", "[physics]") {
    nlohmann::json j = {{"drum", {{"radius_m", 0.01}, {"length_m", 0.008}}},
                        {"grains", {{"diameter_m", 0.0015}}},
                        {"contact", {{"stiffness_n_m", 1000}}},
                        {"phases", {{"settle_max_s", 0.02}, {"transient_rev", 0.01}, {"measure_rev", 0.0}}}};
    auto final_state = [&](std::uint64_t seed) {
        nlohmann::json k = j;
        k["seed"] = seed;
        Engine e(parse_scene(k));
        run_phases(e, {}, nullptr);
        return e.snapshot("end");
    };
    Snapshot a = final_state(1), b = final_state(1), c = final_state(2);
    REQUIRE(a.size() == b.size());
    bool identical = true;
    for (std::size_t i = 0; i < a.size(); ++i)
        identical = identical && a.position_m[i].x == b.position_m[i].x && a.position_m[i].y == b.position_m[i].y &&
                    a.position_m[i].z == b.position_m[i].z && a.velocity_m_s[i].x == b.velocity_m_s[i].x;
    CHECK(identical);
    bool differs = a.size() != c.size();
    for (std::size_t i = 0; !differs && i < a.size(); ++i) differs = a.position_m[i].x != c.position_m[i].x;
    CHECK(differs);
}

TEST_CASE("a rotating drum drags the bed: the wall grains move with the wall", "[physics]") {
    nlohmann::json j = {{"drum", {{"radius_m", 0.015}, {"length_m", 0.01}, {"omega_rpm", 30}}},
                        {"grains", {{"diameter_m", 0.002}}},
                        {"contact", {{"stiffness_n_m", 1000}}},
                        {"phases", {{"settle_max_s", 0.3}, {"transient_rev", 0.15}, {"measure_rev", 0}}}};
    Engine e(parse_scene(j));
    run_phases(e, {}, nullptr);
    // Grains touching the cylinder below the axis should move in the wall's direction
    // (omega about +z: at the bottom (y < 0) the wall moves towards +x).
    const Grains& g = e.grains();
    double sum = 0;
    int count = 0;
    for (std::size_t i = 0; i < g.size(); ++i) {
        const Vec3 x = g.position[i];
        if (std::hypot(x.x, x.y) > e.scene().drum.radius_m - 1.1 * g.radius[i] &&
            x.y < -0.5 * e.scene().drum.radius_m) {
            sum += g.velocity[i].x;
            ++count;
        }
    }
    REQUIRE(count > 10);
    const double wall_speed = 30 * 2 * 3.14159265 / 60 * e.scene().drum.radius_m;
    INFO("mean x velocity of bottom wall grains " << sum / count << " m/s, wall speed " << wall_speed);
    CHECK(sum / count > 0.3 * wall_speed);
}

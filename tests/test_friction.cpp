// Physics: the wall's static-friction spring (Eq. 3) holds a grain on a slope below
// atan(mu_w) and lets it slide above, at the Coulomb-limited acceleration.
#include <catch2/catch.hpp>

#include <cmath>

#include "helpers.hpp"

using namespace repose;
using namespace repose::test;

namespace {
// A grain resting on the end cap z = 0, gravity tilted by alpha from the cap's normal.
Engine grain_on_slope(double alpha, double mu_w) {
    const double d = 0.0025, g = 9.81;
    nlohmann::json particles = {grain({0, 0, 0.5 * d}, {}, d)};
    nlohmann::json extra = {{"gravity_m_s2", {g * std::sin(alpha), 0.0, -g * std::cos(alpha)}},
                            {"contact", {{"friction_pw", mu_w}}}};
    return Engine(explicit_scene(particles, extra));
}
}  // namespace

TEST_CASE("a grain on a wall tilted below atan(mu_w) stays put", "[physics]") {
    const double mu_w = 0.4, alpha = std::atan(mu_w) - 2.0 * 3.14159265358979 / 180.0;
    Engine e = grain_on_slope(alpha, mu_w);
    e.advance(0.05);  // the first bounce dies out
    const double x0 = e.grains().position[0].x;
    const double m = 1.0 / e.grains().inv_mass[0];
    double mean_force = 0, peak_ratio = 0;
    const int steps = int(0.2 / e.dt());
    for (int k = 0; k < steps; ++k) {
        e.step();
        mean_force += e.grains().force[0].x / steps;
        peak_ratio = std::max(peak_ratio, std::abs(e.grains().force[0].x) / (mu_w * std::abs(e.grains().force[0].z)));
    }
    const double drift = e.grains().position[0].x - x0;
    INFO("drift " << drift << " m in 0.2 s");
    CHECK(std::abs(drift) < 1e-7);
    CHECK(std::abs(e.grains().velocity[0].x) < 1e-5);
    // On average the spring carries the whole downhill pull, and never reaches its cap.
    // (Eq. 3 has no tangential dashpot: the spring rings at a small amplitude for ever.)
    CHECK(-mean_force == Approx(m * 9.81 * std::sin(alpha)).epsilon(1e-3));
    CHECK(peak_ratio < 1.0);
}

TEST_CASE("above atan(mu_w) it slides at g (sin a - mu_w cos a)", "[physics]") {
    const double mu_w = 0.4, alpha = std::atan(mu_w) + 5.0 * 3.14159265358979 / 180.0;
    Engine e = grain_on_slope(alpha, mu_w);
    e.advance(0.05);
    const double v0 = e.grains().velocity[0].x, t0 = e.time_s();
    e.advance(0.1);
    const double a = (e.grains().velocity[0].x - v0) / (e.time_s() - t0);
    const double expected = 9.81 * (std::sin(alpha) - mu_w * std::cos(alpha));
    INFO("measured " << a << " m/s^2, expected " << expected);
    CHECK(a == Approx(expected).epsilon(0.01));
    // The friction force sits at the cap, never above it.
    const double m = 1.0 / e.grains().inv_mass[0];
    const double friction = m * 9.81 * std::sin(alpha) - m * a;
    CHECK(friction <= mu_w * m * 9.81 * std::cos(alpha) * (1 + 1e-3));
}

TEST_CASE("grain-grain friction saturates at mu F_n when grains slide", "[physics]") {
    const double d = 0.0025;
    nlohmann::json particles = {grain({0, 0, 0.05}, {0, 0, 0}, d), grain({0, 0.999 * d, 0.05}, {0.3, -0.01, 0}, d)};
    Engine e(explicit_scene(particles, {{"contact", {{"friction_pp", 0.2}}}}));  // forces are computed at start
    const std::size_t a = index_of(e, 0);
    Vec3 f = e.grains().force[a];
    const double f_t = std::abs(f.x), f_n = std::abs(f.y);
    CHECK(f_n > 0);
    CHECK(f_t <= 0.2 * f_n * (1 + 1e-12));
    CHECK(f_t == Approx(0.2 * f_n).epsilon(1e-9));  // 0.3 m/s sliding saturates the viscous force
}

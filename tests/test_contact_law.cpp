// Unit: the contact law's caps, the clamped-oscillator closed form, the dt correction.
#include <catch2/catch.hpp>

#include "engine/contact_constants.hpp"
#include "engine/laws/linear_dashpot.hpp"
#include "engine/random.hpp"

using namespace repose;

TEST_CASE("tangential forces never exceed the Coulomb cap", "[unit]") {
    Random rng(7);
    for (int k = 0; k < 10000; ++k) {
        Vec3 v_t{rng.uniform(-2, 2), rng.uniform(-2, 2), 0.0};
        double f_n = rng.uniform(0, 5), mu = rng.uniform(0, 1), gamma = rng.uniform(0, 50);
        Vec3 f = viscous_tangential_force(v_t, gamma, mu, f_n);
        REQUIRE(norm(f) <= mu * f_n * (1 + 1e-12));
        REQUIRE(dot(f, v_t) <= 0.0);  // opposes sliding
        Vec3 xi{rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3)};
        Vec3 n{0, 0, 1};
        Vec3 fs = spring_tangential_force(xi, n, v_t, 1e-5, 1e4, mu, f_n);
        REQUIRE(norm(fs) <= mu * f_n * (1 + 1e-12));
        REQUIRE(std::abs(xi.z) < 1e-15);                    // the spring stays in the tangent plane
        REQUIRE(norm(1e4 * xi) <= mu * f_n * (1 + 1e-12));  // truncated to the cap
    }
}

TEST_CASE("Eq. 2 in both regimes: viscous below the Coulomb cap, sliding at it", "[unit]") {
    // The law picks its regime on squares (no square root while viscous); it must agree with
    // -min(gamma |v_t|, mu F_n) v_t / |v_t| written out, on either side of the switch.
    Random rng(11);
    int viscous = 0, sliding = 0;
    for (int k = 0; k < 10000; ++k) {
        Vec3 v_t{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
        double f_n = rng.uniform(0, 2), mu = rng.uniform(0, 1), gamma = rng.uniform(0, 4);
        double speed = norm(v_t), magnitude = std::min(gamma * speed, mu * f_n);
        Vec3 expected = -(magnitude / speed) * v_t;
        Vec3 f = viscous_tangential_force(v_t, gamma, mu, f_n);
        REQUIRE(norm(f - expected) <= 1e-14 * (1 + norm(expected)));
        (gamma * speed < mu * f_n ? viscous : sliding)++;
    }
    CHECK(viscous > 1000);  // both regimes were tried
    CHECK(sliding > 1000);
    CHECK(norm(viscous_tangential_force({}, 3.0, 0.5, 1.0)) == 0.0);         // no slip, no force
    CHECK(norm(viscous_tangential_force({1, 0, 0}, 3.0, 0.5, 0.0)) == 0.0);  // no load, no friction
}

TEST_CASE("the wall spring holds below the cap: F = -k_s * accumulated displacement", "[unit]") {
    Vec3 xi{};
    Vec3 n{0, 0, 1};
    Vec3 f;
    for (int k = 0; k < 10; ++k) f = spring_tangential_force(xi, n, Vec3{1e-3, 0, 0}, 1e-3, 100.0, 0.4, 1.0);
    CHECK(xi.x == Approx(1e-5));
    CHECK(f.x == Approx(-1e-3));
}

TEST_CASE("no attractive normal force", "[unit]") {
    CHECK(normal_force(1e4, 1.0, 1e-6, 10.0, 1e-9) == 0.0);  // separating fast: the dashpot would pull
    CHECK(normal_force(1e4, 1.0, 1e-6, -1.0, 1e-9) > 0.0);
    // In a step only partly in contact the dashpot sees at most overlap / dt.
    CHECK(normal_force(1e4, 1.0, 1e-6, -1.0, 1e-5) == Approx(1e4 * 1e-6 + 1.0 * 0.1));
}

TEST_CASE("clamped oscillator closed form matches a fine integration", "[unit]") {
    for (double zeta : {0.05, 0.2, 0.5, 0.8}) {
        ClampedOscillator c = clamped_oscillator(zeta);
        DiscreteCollision d = discrete_collision(zeta, 1e-4, 0.5);  // tiny step: the continuous limit
        CHECK(d.restitution == Approx(c.restitution).epsilon(1e-4));
        CHECK(d.duration_omega0 == Approx(c.duration_omega0).epsilon(1e-4));
        CHECK(d.max_overlap_omega0 == Approx(c.max_overlap_omega0).epsilon(1e-4));
    }
    CHECK(clamped_oscillator(0.0).restitution == Approx(1.0));
    CHECK(min_clamped_restitution() == Approx(std::exp(-2.0)).epsilon(0.02));
}

TEST_CASE("velocity Verlet at t_c/20 loses a little restitution; the calibration restores it", "[unit]") {
    const double e = 0.56;
    const double zeta = zeta_for_restitution(e);
    const double h = clamped_oscillator(zeta).duration_omega0 / 20.0;
    double plain = 0, corrected = 0;
    const double zc = calibrate_zeta(e, h);
    for (int k = 0; k < 16; ++k) {
        plain += discrete_collision(zeta, h, (k + 0.5) / 16).restitution / 16;
        corrected += discrete_collision(zc, h, (k + 0.5) / 16).restitution / 16;
    }
    INFO("uncorrected " << plain << ", corrected " << corrected);
    // Our kick-drift-kick scheme feeds the dashpot the half-step velocity, so the lag is
    // small (0.556 for 0.56), not the 3 % of a dashpot fed the previous full step.
    CHECK(std::abs(plain - e) > 0.001);
    CHECK(corrected == Approx(e).epsilon(1e-4));
}

TEST_CASE("the stability limit of undamped velocity Verlet is omega dt = 2", "[unit]") {
    CHECK(stability_limit_h(0.0, 0.0) == Approx(2.0).epsilon(1e-6));
    CHECK(stability_limit_h(0.3, 0.0) < 2.0);
}

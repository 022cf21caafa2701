// Physics: head-on collisions give the configured restitution, the analytic maximum
// overlap and contact time, independent of grain size; momentum and energy behave.
#include <catch2/catch.hpp>

#include "engine/contact_constants.hpp"
#include "engine/random.hpp"
#include "helpers.hpp"

using namespace repose;
using namespace repose::test;

namespace {

struct Measured {
    double restitution, max_overlap_m, contact_time_s;
};

// Follows one contact from the overlap's zero crossing in to its zero crossing out, both
// interpolated within the step.
struct ContactClock {
    double t_start = -1, t_end = -1, max_overlap = 0, prev_overlap;
    explicit ContactClock(double gap) : prev_overlap(-gap) {}
    bool done() const { return t_end >= 0; }
    void sample(double t, double dt, double overlap) {
        if (overlap > 0 && t_start < 0)
            t_start = t - dt * overlap / (overlap - prev_overlap);
        else if (t_start >= 0 && t_end < 0 && overlap <= 0)
            t_end = t - dt * overlap / (overlap - prev_overlap);
        max_overlap = std::max(max_overlap, overlap);
        prev_overlap = overlap;
    }
};

// Two equal grains approaching along x at +-v/2 in the drum's middle.
Measured pair_collision(double d, double v, const nlohmann::json& extra = nlohmann::json::object()) {
    const double gap = 0.3 * d;
    nlohmann::json particles = {grain({-0.5 * d - 0.5 * gap, 0, 0.05}, {0.5 * v, 0, 0}, d),
                                grain({0.5 * d + 0.5 * gap, 0, 0.05}, {-0.5 * v, 0, 0}, d)};
    Engine e(explicit_scene(particles, extra));
    ContactClock clock(gap);
    for (int k_step = 0; k_step < 400000; ++k_step) {
        e.step();
        std::size_t a = index_of(e, 0), b = index_of(e, 1);
        const Grains& g = e.grains();
        double overlap = d - norm(g.position[b] - g.position[a]);
        clock.sample(e.time_s(), e.dt(), overlap);
        if (clock.done() && overlap < 0) break;
    }
    std::size_t a = index_of(e, 0), b = index_of(e, 1);
    double v_after = e.grains().velocity[b].x - e.grains().velocity[a].x;
    return {v_after / v, clock.max_overlap, clock.t_end - clock.t_start};
}

// One grain flying into the end cap at z = 0.
Measured wall_collision(double d, double v) {
    const double gap = 0.3 * d;
    nlohmann::json particles = {grain({0, 0, 0.5 * d + gap}, {0, 0, -v}, d)};
    Engine e(explicit_scene(particles));
    ContactClock clock(gap);
    for (int k_step = 0; k_step < 400000; ++k_step) {
        e.step();
        double overlap = 0.5 * d - e.grains().position[0].z;
        clock.sample(e.time_s(), e.dt(), overlap);
        if (clock.done() && overlap < 0) break;
    }
    return {e.grains().velocity[0].z / v, clock.max_overlap, clock.t_end - clock.t_start};
}

}  // namespace

TEST_CASE("pair restitution, overlap and contact time at 1 mm and 5 mm", "[physics]") {
    for (double d : {0.001, 0.005}) {
        const double v = 0.5;
        Measured m = pair_collision(d, v);
        Scene s = explicit_scene(nlohmann::json::array({grain({0, 0, 0.05}, {}, d)}));
        Engine probe(s);
        const auto& c = probe.constants();
        const double m_eff = 0.5 * grain_mass(d, 1300.0);
        const double omega0 = std::sqrt(c.k_n / m_eff);
        ClampedOscillator analytic = clamped_oscillator(c.zeta_pp);
        INFO("d = " << d << ": e = " << m.restitution << ", max overlap " << m.max_overlap_m << " m, t_c "
                    << m.contact_time_s << " s");
        CHECK(m.restitution == Approx(0.56).epsilon(0.01));
        CHECK(m.max_overlap_m == Approx(v / omega0 * analytic.max_overlap_omega0).epsilon(0.01));
        // Overlap duration: the time the force acts (the contact time) plus coasting out.
        // At t_c/20 the discrete contact is 1.35 % short (the dt-corrected dashpot is
        // stronger); at t_c/50 the gap closes to well under 1 %.
        CHECK(m.contact_time_s == Approx(analytic.overlap_duration_omega0 / omega0).epsilon(0.02));
        Measured fine = pair_collision(d, v, {{"time", {{"steps_per_contact", 50}}}});
        CHECK(fine.contact_time_s == Approx(analytic.overlap_duration_omega0 / omega0).epsilon(0.01));
        CHECK(fine.restitution == Approx(0.56).epsilon(0.01));
        CHECK(c.contact_time_pair_s == Approx(analytic.duration_omega0 / omega0).epsilon(1e-9));
    }
}

TEST_CASE("wall restitution, overlap and contact time at 1 mm and 5 mm", "[physics]") {
    for (double d : {0.001, 0.005}) {
        const double v = 0.5;
        Measured m = wall_collision(d, v);
        Scene s = explicit_scene(nlohmann::json::array({grain({0, 0, 0.05}, {}, d)}));
        Engine probe(s);
        const auto& c = probe.constants();
        const double omega0 = std::sqrt(c.k_n / grain_mass(d, 1300.0));
        ClampedOscillator analytic = clamped_oscillator(c.zeta_pw);
        INFO("d = " << d << ": e = " << m.restitution);
        CHECK(m.restitution == Approx(0.77).epsilon(0.01));
        CHECK(m.max_overlap_m == Approx(v / omega0 * analytic.max_overlap_omega0).epsilon(0.01));
        CHECK(m.contact_time_s == Approx(analytic.overlap_duration_omega0 / omega0).epsilon(0.01));
        CHECK(c.contact_time_wall_s == Approx(analytic.duration_omega0 / omega0).epsilon(1e-9));
    }
}

TEST_CASE("restitution does not depend on the entry phase or speed", "[physics]") {
    // Different speeds put the first contact step at different fractions of dt.
    for (double v : {0.11, 0.37, 0.93, 1.71}) {
        INFO("v = " << v);
        CHECK(pair_collision(0.0025, v).restitution == Approx(0.56).epsilon(0.01));
        CHECK(wall_collision(0.0025, v).restitution == Approx(0.77).epsilon(0.01));
    }
}

TEST_CASE("oblique pair collisions conserve momentum and never gain kinetic energy", "[physics]") {
    Random rng(3);
    for (int k = 0; k < 50; ++k) {
        const double d = 0.0025, b = rng.uniform(0, 0.95) * d;  // impact parameter
        Vec3 va{rng.uniform(0.1, 1.0), rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2)};
        nlohmann::json particles = {grain({-1.2 * d, 0, 0.05}, va, d), grain({0, b, 0.05}, {}, d)};
        Engine e(explicit_scene(particles));
        auto momentum = [&] {
            Vec3 p{};
            for (std::size_t i = 0; i < e.size(); ++i) p += (1.0 / e.grains().inv_mass[i]) * e.grains().velocity[i];
            return p;
        };
        const Vec3 p0 = momentum();
        const double ke0 = e.kinetic_energy_j();
        e.advance(0.01);
        REQUIRE(norm(momentum() - p0) <= 1e-12 * norm(p0));
        const std::size_t i0 = index_of(e, 0), i1 = index_of(e, 1);
        REQUIRE(norm(e.grains().position[i0] - e.grains().position[i1]) > d);  // apart again
        REQUIRE(e.kinetic_energy_j() <= ke0 * (1 + 1e-12));
    }
}

TEST_CASE("grazing wall collisions never gain kinetic energy", "[physics]") {
    Random rng(4);
    for (int k = 0; k < 50; ++k) {
        const double d = 0.0025, angle = rng.uniform(0.01, 1.5);  // from the wall's normal
        const double v = rng.uniform(0.1, 1.5);
        // Into the cylinder (x towards +R) with a tangential component along y and z.
        Vec3 vel{v * std::cos(angle), v * std::sin(angle) * 0.6, v * std::sin(angle) * 0.8};
        nlohmann::json particles = {grain({0.05 - 0.5 * d - 0.2 * d, 0, 0.05}, vel, d)};
        Engine e(explicit_scene(particles));
        const double ke0 = e.kinetic_energy_j();
        e.advance(0.004);
        REQUIRE(e.grains().position[0].x < 0.05 - 0.5 * d);  // it left the wall
        REQUIRE(e.kinetic_energy_j() <= ke0 * (1 + 1e-12));
    }
}

TEST_CASE("without damping, friction and gravity, energy is conserved over many collisions", "[physics]") {
    Random rng(5);
    nlohmann::json particles = nlohmann::json::array();
    const double R = 0.012, L = 0.02, d = 0.002;
    // A loose lattice of 150 grains with random velocities bouncing in a closed drum.
    for (double z = 1.5 * d; z < L - d && particles.size() < 150; z += 1.6 * d)
        for (double x = -R + d; x < R - d; x += 1.6 * d)
            for (double y = -R + d; y < R - d; y += 1.6 * d)
                if (std::hypot(x, y) < R - d && particles.size() < 150)
                    particles.push_back(
                        grain({x, y, z}, {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)}, d));
    nlohmann::json elastic = {
        {"drum", {{"radius_m", R}, {"length_m", L}}},
        {"contact", {{"restitution_pp", 1.0}, {"restitution_pw", 1.0}, {"friction_pp", 0.0}, {"friction_pw", 0.0}}}};
    Engine e(explicit_scene(particles, elastic));
    auto total_energy = [&] {
        // Kinetic plus the springs' stored energy 1/2 k delta^2 (pairs and walls).
        const Grains& g = e.grains();
        double u = 0;
        for (std::size_t i = 0; i < g.size(); ++i) {
            for (std::size_t j = i + 1; j < g.size(); ++j) {
                double overlap = g.radius[i] + g.radius[j] - norm(g.position[i] - g.position[j]);
                if (overlap > 0) u += 0.5 * e.constants().k_n * overlap * overlap;
            }
            double rho = std::hypot(g.position[i].x, g.position[i].y);
            double ow = rho + g.radius[i] - R, oz0 = g.radius[i] - g.position[i].z,
                   oz1 = g.position[i].z + g.radius[i] - L;
            for (double o : {ow, oz0, oz1})
                if (o > 0) u += 0.5 * e.constants().k_n * o * o;
        }
        return e.kinetic_energy_j() + u;
    };
    const double e0 = total_energy();
    double worst = 0;
    for (int k = 0; k < 40; ++k) {
        e.advance(0.0025);
        worst = std::max(worst, std::abs(total_energy() - e0) / e0);
    }
    INFO("worst relative energy error " << worst << " over " << e.steps() << " steps");
    // Velocity Verlet is symplectic: the error stays bounded at O((omega dt)^2) of the
    // energy in contact at any moment, far below this.
    CHECK(worst < 2e-3);
}

// Unit: the Verlet list gives the same forces as a brute-force O(N^2) reference, closest partners first.
#include <catch2/catch.hpp>

#include "engine/laws/linear_dashpot.hpp"
#include "engine/neighbour_list.hpp"
#include "engine/random.hpp"
#include "helpers.hpp"

using namespace repose;
using namespace repose::test;

namespace {

// Brute force over all pairs and walls with the engine's own constants.
std::vector<Vec3> reference_forces(const Engine& e) {
    const Grains& g = e.grains();
    const ContactConstants& c = e.constants();
    DrumWalls walls{e.scene().drum.radius_m, e.scene().drum.length_m, e.omega()};
    std::vector<Vec3> f(g.size());
    for (std::size_t i = 0; i < g.size(); ++i) {
        for (std::size_t j = i + 1; j < g.size(); ++j) {
            Vec3 d = g.position[i] - g.position[j];
            double reach = g.radius[i] + g.radius[j], dist = norm(d);
            if (dist >= reach) continue;
            double m_eff = 1.0 / (g.inv_mass[i] + g.inv_mass[j]), f_n;
            ContactGeometry geo{reach - dist, (1.0 / dist) * d, g.velocity[i] - g.velocity[j]};
            Vec3 fij =
                pair_contact_force(geo, c.k_n, c.pair.normal(m_eff), c.pair.tangential(m_eff), c.mu_pp, c.dt_s, f_n);
            f[i] += fij;
            f[j] -= fij;
        }
        ContactGeometry geo;
        double f_n;
        Vec3 spring{};
        if (walls.cylinder(g.position[i], g.radius[i], g.velocity[i], geo))
            f[i] +=
                wall_contact_force(geo, c.k_n, c.wall.normal(1 / g.inv_mass[i]), c.k_s, c.mu_pw, c.dt_s, spring, f_n);
        spring = {};
        if (walls.cap(g.position[i], g.radius[i], g.velocity[i], geo))
            f[i] +=
                wall_contact_force(geo, c.k_n, c.wall.normal(1 / g.inv_mass[i]), c.k_s, c.mu_pw, c.dt_s, spring, f_n);
    }
    return f;
}

void compare_with_brute_force(double d_small, double d_large, int n, std::uint64_t seed) {
    Random rng(seed);
    nlohmann::json particles = nlohmann::json::array();
    const double R = 0.02, L = 0.03;
    for (int k = 0; k < n; ++k) {
        double d = rng.uniform() < 0.5 ? d_small : d_large * rng.uniform(0.8, 1.0);
        double r = 0.5 * d;
        double rho = std::sqrt(rng.uniform()) * (R - r), phi = rng.uniform(0, 6.283185307179586);
        Vec3 x{rho * std::cos(phi), rho * std::sin(phi), rng.uniform(r, L - r)};
        Vec3 v{rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)};
        particles.push_back(grain(x, v, d));
    }
    Scene s = explicit_scene(particles, {{"drum", {{"radius_m", R}, {"length_m", L}}}});
    Engine e(s);  // computes forces once on construction
    std::vector<Vec3> ref = reference_forces(e);
    std::size_t contacts = 0;
    for (std::size_t i = 0; i < e.size(); ++i) {
        Vec3 a = e.grains().force[i], b = ref[i];
        double scale = std::max(norm(b), 1e-12);
        if (norm(b) > 0) ++contacts;
        REQUIRE(norm(a - b) <= 1e-9 * scale + 1e-15);
    }
    CHECK(contacts > std::size_t(n / 4));  // the packing really is in contact
}

}  // namespace

TEST_CASE("Verlet list forces equal brute force, monodisperse", "[unit]") {
    compare_with_brute_force(0.002, 0.002, 1500, 1);
}

TEST_CASE("Verlet list forces equal brute force, 10:1 polydisperse", "[unit]") {
    compare_with_brute_force(0.0004, 0.004, 1500, 2);
}

// The force loop's speed relies on each grain's partners coming closest first (its contact
// test then runs taken...taken, not-taken...: learnable by the branch predictor).
TEST_CASE("Verlet list holds each grain's partners closest first", "[unit]") {
    Random rng(3);
    const std::size_t n = 2000;
    const double skin = 0.0004;
    std::vector<Vec3> x(n);
    std::vector<double> r(n);
    for (std::size_t i = 0; i < n; ++i) {
        r[i] = rng.uniform(0.0008, 0.0012);
        x[i] = {rng.uniform(0, 0.02), rng.uniform(0, 0.02), rng.uniform(0, 0.02)};
    }
    NeighbourList list;
    list.configure({0, 0, 0}, {0.02, 0.02, 0.02}, 0.0024, skin);
    list.build(x, r);
    std::size_t pairs = 0, shuffled = 0;
    for (std::size_t i = 0; i < n; ++i) {
        double last_gap = -1e9;
        for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
            const std::uint32_t j = list.partners()[k];
            const double gap = norm(x[i] - x[j]) - r[i] - r[j];
            REQUIRE(gap < skin);
            // float keys: ties within a float's rounding may come either way
            if (gap < last_gap - 1e-9) ++shuffled;
            last_gap = std::max(last_gap, gap);
            ++pairs;
        }
    }
    CHECK(pairs > n);  // dense enough that most lists hold several partners
    CHECK(shuffled == 0);
}

TEST_CASE("Verlet list's lead is its farthest partner ahead, a periodic seam aside, and survives a restore", "[unit]") {
    // Grains 1 mm apart on a line along z in a periodic box of 10 mm: a reach of 1.5 mm (1 mm
    // grains, a 0.5 mm skin) pairs each grain with the next one; across the seam grain 0
    // pairs with grain 9, which is half the bed away or more and is left out of the lead.
    NeighbourList list;
    const double period = 0.01;
    list.configure({-0.002, -0.002, 0}, {0.002, 0.002, period}, 0.001, 0.0005, period);
    std::vector<Vec3> x;
    std::vector<double> r;
    for (int k = 0; k < 10; ++k) x.push_back({0, 0, 0.0005 + 0.001 * k}), r.push_back(0.0005);
    list.build(x, r);
    REQUIRE(list.begin(0) < list.end(0));
    CHECK(list.lead() == 1);
    // Closer together, 0.7 mm, and no seam: partners 1 and 2 ahead (1.4 mm is within reach).
    x = {};
    for (int k = 0; k < 10; ++k) x.push_back({0, 0, 0.0005 + 0.0007 * k});
    list.configure({-0.002, -0.002, 0}, {0.002, 0.002, period}, 0.001, 0.0005);
    list.build(x, r);
    CHECK(list.lead() == 2);
    std::vector<std::uint32_t> start = list.starts(), partner = list.partners();
    partner[start[0]] = 3;  // a restored list is measured, not trusted to match the last build
    NeighbourList restored;
    restored.restore(start, partner);
    CHECK(restored.lead() == 3);
}

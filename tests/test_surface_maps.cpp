// The numbers behind the middle and 3-D views: the slab solid fraction and the surface
// height field, checked against beds whose answers are known.
#include <catch2/catch.hpp>
#include <cmath>

#include "analysis/concentration_map.hpp"
#include "analysis/height_field.hpp"
#include "render/synthetic_snapshot.hpp"

using namespace repose;

namespace {
Snapshot one_grain(Vec3 at, double d) {
    Snapshot s;
    s.drum_radius_m = 0.02;
    s.drum_length_m = 0.04;
    s.gravity_m_s2 = {0, -9.81, 0};
    s.id = {0};
    s.position_m = {at};
    s.velocity_m_s = {Vec3{}};
    s.diameter_m = {d};
    return s;
}
}  // namespace

TEST_CASE("concentration map: a grain inside the slab integrates to its volume", "[unit]") {
    const double d = 0.004, thickness = 0.006, cell = d / 20;
    for (double blur : {0.0, d / 3}) {
        const auto m = concentration_map(one_grain({0.001, -0.002, 0.02}, d), 0.02, thickness, cell, blur);
        double volume = 0;
        for (double f : m.fraction) volume += f * m.cell_m * m.cell_m * thickness;
        const double sphere = M_PI / 6 * d * d * d;
        INFO("blur " << blur << ": " << volume << " vs " << sphere);
        CHECK(volume == Approx(sphere).epsilon(0.01));
    }
}

TEST_CASE("concentration map: a grain half outside the slab counts half; one outside counts nothing", "[unit]") {
    const double d = 0.004, thickness = 0.004, cell = d / 20;
    auto volume_at = [&](double z) {
        const auto m = concentration_map(one_grain({0, 0, z}, d), 0.02, thickness, cell, 0);
        double v = 0;
        for (double f : m.fraction) v += f * m.cell_m * m.cell_m * thickness;
        return v;
    };
    const double sphere = M_PI / 6 * d * d * d;
    CHECK(volume_at(0.02 + 0.5 * thickness) == Approx(0.5 * sphere).epsilon(0.01));  // centre on the slab's face
    CHECK(volume_at(0.02 + thickness + 0.5 * d + 1e-6) == 0.0);
    // The fraction never exceeds 1 where one grain fills the slab's whole thickness.
    const auto m = concentration_map(one_grain({0, 0, 0.02}, 0.01), 0.02, 0.002, 0.0005, 0);
    double top = 0;
    for (double f : m.fraction) top = std::max(top, f);
    CHECK(top == Approx(1.0).margin(1e-12));
}

TEST_CASE("concentration map: the synthetic lattice bed shows its packing fraction", "[unit]") {
    SyntheticBed bed;  // cubic lattice of spacing d: solid fraction pi/6 = 0.524 inside
    const Snapshot s = synthetic_snapshot(bed);
    const auto m = concentration_map(s, 0.5 * bed.length_m, 4 * bed.diameter_m, bed.diameter_m / 6, 0);
    // Average over a region well inside the bed (below the surface, away from the wall).
    double sum = 0;
    int n = 0;
    for (int j = 0; j < m.cells; ++j)
        for (int i = 0; i < m.cells; ++i) {
            const double x = m.origin_m + i * m.cell_m, y = m.origin_m + j * m.cell_m;
            if (std::hypot(x - 0.004, y + 0.018) < 0.008) sum += m.at(i, j), ++n;
        }
    REQUIRE(n > 100);
    CHECK(sum / n == Approx(M_PI / 6).epsilon(0.06));
}

TEST_CASE("height field: the slope in the middle of the chord follows the bed's Theta(z)", "[unit]") {
    SyntheticBed bed;
    bed.length_m = 0.06;
    bed.theta_inf_deg = 35;
    bed.delta_theta_deg = 6;
    bed.zeta_m = 0.006;
    const Snapshot s = synthetic_snapshot(bed);
    const HeightField h = height_field(s, 2 * bed.diameter_m);
    auto mean_slope_at = [&](int k) {
        double sum = 0;
        int n = 0;
        for (int i = 0; i < h.across_bins; ++i) {
            const double across = h.across0_m + i * h.bin_m;
            if (std::abs(across) < 0.4 * bed.radius_m && !std::isnan(h.slope(i, k))) sum += h.slope(i, k), ++n;
        }
        return n ? sum / n : NAN;
    };
    const int mid = h.z_bins / 2;
    const double z_mid = (mid + 0.5) * h.z_bin_m;
    const double expected_mid =
        bed.theta_inf_deg +
        bed.delta_theta_deg * (std::exp(-z_mid / bed.zeta_m) + std::exp(-(bed.length_m - z_mid) / bed.zeta_m));
    CHECK(mean_slope_at(mid) == Approx(expected_mid).margin(2.0));
    // The rise near the cap shows: the first row is steeper than the middle.
    CHECK(mean_slope_at(0) > mean_slope_at(mid) + 2.0);
    CHECK(h.frame.up.y == Approx(1.0));
}

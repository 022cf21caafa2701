// Physics (analysis): both angle estimates recover the tilt of synthetic beds.
#include <catch2/catch.hpp>

#include <cmath>

#include "analysis/slice_angle.hpp"
#include "engine/neighbour_list.hpp"
#include "engine/random.hpp"

using namespace repose;

namespace {
// Random non-overlapping grains (sequential insertion) filling the half-disk below a line
// through the axis at angle theta, in a slab 0 <= z < thickness.
Snapshot tilted_half_disk(double theta_deg, double R, double d, double thickness, std::uint64_t seed) {
    const double t = theta_deg * 3.14159265358979 / 180.0;
    const Vec3 normal{-std::sin(t), std::cos(t), 0};  // the surface's upward normal
    Snapshot s;
    s.drum_radius_m = R;
    s.drum_length_m = thickness;
    s.gravity_m_s2 = {0, -9.81, 0};
    s.omega_rad_s = 1.0;
    Random rng(seed);
    const double r = 0.5 * d;
    // A coarse grid of occupied cells keeps the overlap check O(1).
    const double cell = d;
    const int n = int(std::ceil(2 * R / cell)) + 2, nz = int(std::ceil(thickness / cell)) + 2;
    std::vector<std::vector<Vec3>> grid(std::size_t(n) * n * nz);
    auto index = [&](Vec3 p) {
        int ix = int((p.x + R) / cell) + 1, iy = int((p.y + R) / cell) + 1, iz = int(p.z / cell) + 1;
        return (std::size_t(iz) * n + iy) * n + ix;
    };
    for (int attempt = 0; attempt < 3000000; ++attempt) {
        Vec3 p{rng.uniform(-R, R), rng.uniform(-R, R), rng.uniform(r, thickness - r)};
        if (std::hypot(p.x, p.y) > R - r || dot(p, normal) > 0) continue;
        bool free = true;
        int ix = int((p.x + R) / cell) + 1, iy = int((p.y + R) / cell) + 1, iz = int(p.z / cell) + 1;
        for (int dz = -1; dz <= 1 && free; ++dz)
            for (int dy = -1; dy <= 1 && free; ++dy)
                for (int dx = -1; dx <= 1 && free; ++dx) {
                    int x = ix + dx, y = iy + dy, z = iz + dz;
                    if (x < 0 || y < 0 || z < 0 || x >= n || y >= n || z >= nz) continue;
                    for (const Vec3& q : grid[(std::size_t(z) * n + y) * n + x])
                        if (norm2(q - p) < d * d) {
                            free = false;
                            break;
                        }
                }
        if (!free) continue;
        grid[index(p)].push_back(p);
        s.id.push_back(std::uint32_t(s.id.size()));
        s.position_m.push_back(p);
        s.velocity_m_s.push_back({});
        s.diameter_m.push_back(d);
    }
    return s;
}
}  // namespace

TEST_CASE("synthetic tilted beds: both estimates within 0.5 degrees", "[physics]") {
    for (double theta : {25.0, 33.0, 45.0}) {
        Snapshot s = tilted_half_disk(theta, 0.05, 0.002, 0.008, 11);
        SliceAngle a = measure_slice(s, 0.0, 0.008, {0.002, 0.6, 5.0});
        INFO("theta " << theta << ": surface line " << a.theta_deg << " (" << a.surface_points << " points), centroid "
                      << a.theta_centroid_deg << ", grains " << s.size());
        REQUIRE(a.valid);
        CHECK(a.theta_deg == Approx(theta).margin(0.5));
        CHECK(a.theta_centroid_deg == Approx(theta).margin(0.5));
    }
}

TEST_CASE("a slice with no grains is not valid", "[unit]") {
    Snapshot s = tilted_half_disk(30, 0.035, 0.0025, 0.005, 1);
    SliceAngle a = measure_slice(s, 1.0, 2.0, {0.0025, 0.6, 5.0});
    CHECK_FALSE(a.valid);
}

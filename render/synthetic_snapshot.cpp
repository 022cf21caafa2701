#include "synthetic_snapshot.hpp"

#include <cmath>

#include "engine/random.hpp"
#include "engine/units.hpp"

namespace repose {

namespace {}

Snapshot synthetic_snapshot(const SyntheticBed& bed) {
    Snapshot s;
    s.time_s = bed.time_s;
    s.drum_radius_m = bed.radius_m;
    s.drum_length_m = bed.length_m;
    s.omega_rad_s = rad_s_from_rpm(bed.omega_rpm);
    s.drum_angle_rad = std::fmod(s.omega_rad_s * bed.time_s, 2 * kPi);
    s.gravity_m_s2 = {0, -bed.gravity_m_s2, 0};
    s.phase = "measure";
    s.step = std::uint64_t(std::llround(bed.time_s * 1e6));
    Random random(bed.seed);
    const double d = bed.diameter_m, jitter = 0.02 * d, flow_depth = 3 * d, surface_speed = 0.3;
    const int across = int(std::floor(2 * bed.radius_m / d)), layers = int(std::floor(bed.length_m / d));
    std::uint32_t next_id = 0;
    for (int k = 0; k < layers; ++k) {
        const double z = (k + 0.5) * d;
        const double theta = (bed.theta_inf_deg + bed.delta_theta_deg * (std::exp(-z / bed.zeta_m) +
                                                                         std::exp(-(bed.length_m - z) / bed.zeta_m))) *
                             kPi / 180;
        const double c = std::cos(theta), sn = std::sin(theta);
        for (int j = 0; j < across; ++j)
            for (int i = 0; i < across; ++i) {
                Vec3 p{(i + 0.5) * d - bed.radius_m, (j + 0.5) * d - bed.radius_m, z};
                p.x += random.uniform(-jitter, jitter);
                p.y += random.uniform(-jitter, jitter);
                p.z += random.uniform(-jitter, jitter);
                const double depth = p.x * sn - p.y * c;  // below the surface line through the axis
                if (depth < 0 || std::hypot(p.x, p.y) > bed.radius_m - 0.5 * d) continue;
                Vec3 v = depth < flow_depth ? Vec3{-c, -sn, 0} * (surface_speed * (1 - depth / flow_depth))
                                            : Vec3{-p.y, p.x, 0} * s.omega_rad_s;
                s.id.push_back(next_id++);
                s.position_m.push_back(p);
                s.velocity_m_s.push_back(v);
                s.diameter_m.push_back(d);
            }
    }
    return s;
}

double synthetic_length_for(const SyntheticBed& bed, std::size_t grains) {
    SyntheticBed one = bed;
    one.length_m = bed.diameter_m;
    one.delta_theta_deg = 0;
    const double per_layer = double(synthetic_snapshot(one).size());
    return std::ceil(double(grains) / per_layer) * bed.diameter_m;
}

}  // namespace repose

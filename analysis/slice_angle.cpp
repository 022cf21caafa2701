#include "slice_angle.hpp"

#include <cmath>
#include <map>

namespace repose {

SliceAngle measure_slice(const Snapshot& s, double z_lo, double z_hi, double w, double chord_fraction) {
    constexpr double kDeg = 180.0 / 3.14159265358979323846;
    SliceAngle out;
    const double gn = std::hypot(s.gravity_m_s2.x, s.gravity_m_s2.y);
    const Vec3 up = gn > 0 ? Vec3{-s.gravity_m_s2.x / gn, -s.gravity_m_s2.y / gn, 0} : Vec3{0, 1, 0};
    const Vec3 side{up.y, -up.x, 0};
    const double sense = s.omega_rad_s < 0 ? -1.0 : 1.0;

    std::map<long, std::pair<double, double>> top;  // column -> (across, height) of its top grain
    double cs = 0, cu = 0, mass = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const Vec3 p = s.position_m[i];
        if (p.z < z_lo || p.z >= z_hi) continue;
        const double across = dot(p, side), height = dot(p, up);
        const double m = s.diameter_m[i] * s.diameter_m[i] * s.diameter_m[i];
        cs += m * across;
        cu += m * height;
        mass += m;
        long column = long(std::floor(across / w));
        auto it = top.find(column);
        if (it == top.end() || it->second.second < height) top[column] = {across, height};
    }
    if (mass == 0) return out;
    out.theta_centroid_deg = sense * std::atan2(cs, -cu) * kDeg;

    // The surface chord runs between the outermost columns; keep its central part, away
    // from the walls where the surface curves.
    double lo = 1e300, hi = -1e300;
    for (const auto& [c, point] : top) {
        lo = std::min(lo, point.first);
        hi = std::max(hi, point.first);
    }
    const double mid = 0.5 * (lo + hi), half = 0.5 * chord_fraction * (hi - lo);
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const auto& [c, point] : top) {
        if (std::abs(point.first - mid) > half) continue;
        n += 1;
        sx += point.first;
        sy += point.second;
        sxx += point.first * point.first;
        sxy += point.first * point.second;
    }
    out.surface_points = int(n);
    const double denominator = n * sxx - sx * sx;
    if (n < 5 || denominator <= 0) return out;
    const double slope = (n * sxy - sx * sy) / denominator;
    out.theta_deg = sense * std::atan(slope) * kDeg;
    out.valid = true;
    return out;
}

}  // namespace repose

#include "wall_slip.hpp"

namespace repose {

WallSpeed wall_speed_ratio(const Snapshot& s, double gap_fraction) {
    WallSpeed w;
    const double omega = s.omega_rad_s, radius = s.drum_radius_m;
    double moving = 0, rigid = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const Vec3& x = s.position_m[i];
        const double d = s.diameter_m[i];
        const double rho = std::hypot(x.x, x.y);
        if (rho + 0.5 * d < radius - gap_fraction * d || rho <= 0) continue;
        const Vec3& v = s.velocity_m_s[i];
        moving += (x.x * v.y - x.y * v.x) / rho;  // (z^ x rho^) . v
        rigid += omega * rho;
        ++w.grains;
    }
    if (w.grains > 0 && rigid != 0) w.ratio = moving / rigid;
    return w;
}

}  // namespace repose

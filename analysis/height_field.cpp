#include "height_field.hpp"

#include <algorithm>
#include <cmath>

#include "engine/units.hpp"

namespace repose {

HeightField height_field(const Snapshot& s, double bin_m) {
    HeightField h;
    h.frame = slice_frame(s);
    const double R = s.drum_radius_m;
    h.across_bins = std::max(1, int(std::ceil(2 * R / bin_m)));
    h.bin_m = 2 * R / h.across_bins;
    h.across0_m = -R + 0.5 * h.bin_m;
    h.z_bins = std::max(1, int(std::round(s.drum_length_m / bin_m)));
    h.z_bin_m = s.drum_length_m / h.z_bins;
    const std::size_t n = std::size_t(h.across_bins) * h.z_bins;
    std::vector<double> top(n, NAN);
    for (std::size_t g = 0; g < s.size(); ++g) {
        const Vec3 p = s.position_m[g];
        const int i = std::clamp(int(std::floor((dot(p, h.frame.side) + R) / h.bin_m)), 0, h.across_bins - 1);
        const int k = std::clamp(int(std::floor(p.z / h.z_bin_m)), 0, h.z_bins - 1);
        const double t = dot(p, h.frame.up) + 0.5 * s.diameter_m[g];
        double& cell = top[std::size_t(k) * h.across_bins + i];
        if (!(cell >= t)) cell = t;  // NaN compares false
    }
    h.height_m.assign(n, NAN);
    for (int k = 0; k < h.z_bins; ++k)
        for (int i = 0; i < h.across_bins; ++i) {
            if (std::isnan(top[std::size_t(k) * h.across_bins + i])) continue;
            double sum = 0;
            int count = 0;
            for (int dk = -1; dk <= 1; ++dk)
                for (int di = -1; di <= 1; ++di) {
                    const int ii = i + di, kk = k + dk;
                    if (ii < 0 || kk < 0 || ii >= h.across_bins || kk >= h.z_bins) continue;
                    const double v = top[std::size_t(kk) * h.across_bins + ii];
                    if (!std::isnan(v)) sum += v, ++count;
                }
            h.height_m[std::size_t(k) * h.across_bins + i] = sum / count;
        }
    const double sense = s.omega_rad_s < 0 ? -1.0 : 1.0;
    h.slope_deg.assign(n, NAN);
    for (int k = 0; k < h.z_bins; ++k)
        for (int i = 1; i + 1 < h.across_bins; ++i) {
            const double a = h.height(i - 1, k), b = h.height(i + 1, k);
            if (std::isnan(a) || std::isnan(b)) continue;
            h.slope_deg[std::size_t(k) * h.across_bins + i] = sense * std::atan((b - a) / (2 * h.bin_m)) * 180 / kPi;
        }
    return h;
}

}  // namespace repose

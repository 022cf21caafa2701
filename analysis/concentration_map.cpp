#include "concentration_map.hpp"

#include <algorithm>
#include <cmath>

namespace repose {

namespace {

// Separable Gaussian blur, truncated at 3 sigma, with the kernel renormalised at the edges.
void blur(std::vector<double>& f, int n, double sigma_cells) {
    if (sigma_cells <= 0.25) return;
    const int half = int(std::ceil(3 * sigma_cells));
    std::vector<double> kernel(2 * half + 1);
    for (int k = -half; k <= half; ++k) kernel[k + half] = std::exp(-0.5 * k * k / (sigma_cells * sigma_cells));
    std::vector<double> tmp(f.size());
    for (int pass = 0; pass < 2; ++pass) {
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                double sum = 0, weight = 0;
                for (int k = -half; k <= half; ++k) {
                    const int ii = pass == 0 ? i + k : i, jj = pass == 0 ? j : j + k;
                    if (ii < 0 || jj < 0 || ii >= n || jj >= n) continue;
                    sum += kernel[k + half] * f[std::size_t(jj) * n + ii];
                    weight += kernel[k + half];
                }
                tmp[std::size_t(j) * n + i] = sum / weight;
            }
        f.swap(tmp);
    }
}

}  // namespace

ConcentrationMap concentration_map(const Snapshot& s, double z_centre_m, double thickness_m, double cell_m,
                                   double blur_sigma_m) {
    ConcentrationMap m;
    const double R = s.drum_radius_m;
    m.cells = std::max(1, int(std::ceil(2 * R / cell_m)));
    m.cell_m = 2 * R / m.cells;
    m.origin_m = -R + 0.5 * m.cell_m;
    m.fraction.assign(std::size_t(m.cells) * m.cells, 0.0);
    const double z_lo = z_centre_m - 0.5 * thickness_m, z_hi = z_centre_m + 0.5 * thickness_m;
    for (std::size_t g = 0; g < s.size(); ++g) {
        const Vec3 p = s.position_m[g];
        const double r = 0.5 * s.diameter_m[g];
        if (p.z + r <= z_lo || p.z - r >= z_hi) continue;
        const int i0 = std::max(0, int(std::floor((p.x - r - m.origin_m) / m.cell_m))),
                  i1 = std::min(m.cells - 1, int(std::ceil((p.x + r - m.origin_m) / m.cell_m)));
        const int j0 = std::max(0, int(std::floor((p.y - r - m.origin_m) / m.cell_m))),
                  j1 = std::min(m.cells - 1, int(std::ceil((p.y + r - m.origin_m) / m.cell_m)));
        for (int j = j0; j <= j1; ++j)
            for (int i = i0; i <= i1; ++i) {
                const double dx = m.origin_m + i * m.cell_m - p.x, dy = m.origin_m + j * m.cell_m - p.y;
                const double rho2 = dx * dx + dy * dy;
                if (rho2 >= r * r) continue;
                const double half_chord = std::sqrt(r * r - rho2);
                const double chord = std::min(p.z + half_chord, z_hi) - std::max(p.z - half_chord, z_lo);
                if (chord > 0) m.fraction[std::size_t(j) * m.cells + i] += chord / thickness_m;
            }
    }
    blur(m.fraction, m.cells, blur_sigma_m / m.cell_m);
    return m;
}

}  // namespace repose

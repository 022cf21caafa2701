#include "slice_angle.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "engine/units.hpp"

namespace repose {

namespace {
constexpr double kDeg = kDegreesPerRadian;

struct Line {
    double slope = 0, intercept = 0, sse = 0, slope_err = 0;
    int n = 0;
};

Line fit_line(const std::vector<std::pair<double, double>>& p, std::size_t from, std::size_t to) {
    Line l;
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t i = from; i < to; ++i) {
        n += 1;
        sx += p[i].first;
        sy += p[i].second;
        sxx += p[i].first * p[i].first;
        sxy += p[i].first * p[i].second;
    }
    l.n = int(n);
    const double det = n * sxx - sx * sx;
    if (n < 2 || det <= 0) return l;
    l.slope = (n * sxy - sx * sy) / det;
    l.intercept = (sy - l.slope * sx) / n;
    for (std::size_t i = from; i < to; ++i) {
        double r = p[i].second - l.intercept - l.slope * p[i].first;
        l.sse += r * r;
    }
    if (n > 2) l.slope_err = std::sqrt(l.sse / (n - 2) * n / det);
    return l;
}

std::vector<std::pair<double, double>> central(const std::vector<std::pair<double, double>>& surface, double fraction) {
    if (surface.empty()) return {};
    const double lo = surface.front().first, hi = surface.back().first;
    const double mid = 0.5 * (lo + hi), half = 0.5 * fraction * (hi - lo);
    std::vector<std::pair<double, double>> out;
    for (const auto& p : surface)
        if (std::abs(p.first - mid) <= half) out.push_back(p);
    return out;
}
}  // namespace

std::string gravity_problem(const Snapshot& s) {
    const Vec3 g = s.gravity_m_s2;
    char buf[200];
    std::snprintf(buf, sizeof buf, "(%.15g, %.15g, %.15g) m/s^2", g.x, g.y, g.z);
    if (!std::isfinite(g.x) || !std::isfinite(g.y) || !std::isfinite(g.z))
        return std::string("field data gravity_m_s2 = ") + buf + " is not finite";
    if (std::hypot(g.x, g.y) <= 1e-9 * std::max(1.0, std::abs(g.z)))
        return std::string("field data gravity_m_s2 = ") + buf +
               " has no component across the drum's axis (zero, or along z): the bed has no free surface to measure";
    return "";
}

SliceAngle measure_slice(const Snapshot& s, double z_lo, double z_hi, const SliceSpec& spec) {
    std::vector<std::uint32_t> members;
    for (std::size_t i = 0; i < s.size(); ++i)
        if (s.position_m[i].z >= z_lo && s.position_m[i].z < z_hi) members.push_back(std::uint32_t(i));
    return measure_slice(s, members, spec);
}

SliceFrame slice_frame(const Snapshot& s) {
    const double gn = std::hypot(s.gravity_m_s2.x, s.gravity_m_s2.y);
    const Vec3 up = gn > 0 ? Vec3{-s.gravity_m_s2.x / gn, -s.gravity_m_s2.y / gn, 0} : Vec3{0, 1, 0};
    return {Vec3{up.y, -up.x, 0}, up};
}

SliceAngle measure_slice(const Snapshot& s, const std::vector<std::uint32_t>& members, const SliceSpec& spec) {
    SliceAngle out;
    const auto [side, up] = slice_frame(s);
    const double sense = s.omega_rad_s < 0 ? -1.0 : 1.0;
    const double w = spec.column_width_m;

    std::map<long, std::pair<double, double>> top;  // column -> (across, height) of its top grain
    double cs = 0, cu = 0, mass = 0;
    for (std::uint32_t i : members) {
        const Vec3 p = s.position_m[i];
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
    for (const auto& kv : top) out.surface.push_back(kv.second);  // sorted by column

    const auto pts = central(out.surface, spec.chord_fraction);
    out.surface_points = int(pts.size());
    if (pts.size() < 5) return out;
    Line one = fit_line(pts, 0, pts.size());
    out.theta_deg = sense * std::atan(one.slope) * kDeg;
    out.theta_err_deg = one.slope_err / (1 + one.slope * one.slope) * kDeg;
    out.valid = true;
    out.line_slope = one.slope;
    out.line_intercept_m = one.intercept;
    out.chord_lo_m = pts.front().first;
    out.chord_hi_m = pts.back().first;

    // Two lines over the wider chord.
    const auto wide = central(out.surface, 0.9);
    out.theta_lower_deg = out.theta_upper_deg = out.theta_steeper_deg = out.theta_deg;
    if (wide.size() >= 8) {
        Line single = fit_line(wide, 0, wide.size());
        double best = 1e300;
        Line a_best, b_best;
        std::size_t k_best = 0;
        for (std::size_t k = 4; k + 4 <= wide.size(); ++k) {
            Line a = fit_line(wide, 0, k), b = fit_line(wide, k, wide.size());
            if (a.sse + b.sse < best) {
                best = a.sse + b.sse;
                a_best = a;
                b_best = b;
                k_best = k;
            }
        }
        if (k_best > 0) {
            out.theta_lower_deg = sense * std::atan(a_best.slope) * kDeg;
            out.theta_upper_deg = sense * std::atan(b_best.slope) * kDeg;
            out.break_across_m = 0.5 * (wide[k_best - 1].first + wide[k_best].first);
            out.s_shaped = std::abs(out.theta_lower_deg - out.theta_upper_deg) > spec.s_shape_threshold_deg &&
                           best < 0.5 * single.sse;
            out.theta_steeper_deg =
                out.s_shaped ? (std::abs(out.theta_lower_deg) > std::abs(out.theta_upper_deg) ? out.theta_lower_deg
                                                                                              : out.theta_upper_deg)
                             : out.theta_deg;
        }
    }
    return out;
}

}  // namespace repose

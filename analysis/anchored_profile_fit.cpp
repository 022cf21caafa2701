#include "anchored_profile_fit.hpp"

#include <cmath>
#include <limits>

namespace repose {

namespace {

struct Slice {
    double chi2, delta_theta, delta_theta_err;
};

// dTheta by weighted least squares at fixed theta_inf and zeta (the law is linear in it).
Slice at_zeta(const std::vector<ProfilePoint>& pts, double L, double theta_inf, double zeta) {
    double sbb = 0, sby = 0;
    for (const auto& p : pts) {
        const double b = std::exp(-p.z_m / zeta) + std::exp(-(L - p.z_m) / zeta), w = 1 / (p.err_deg * p.err_deg);
        sbb += w * b * b;
        sby += w * b * (p.theta_deg - theta_inf);
    }
    Slice s{0, sby / sbb, 1 / std::sqrt(sbb)};
    for (const auto& p : pts) {
        const double b = std::exp(-p.z_m / zeta) + std::exp(-(L - p.z_m) / zeta);
        const double r = (p.theta_deg - theta_inf - s.delta_theta * b) / p.err_deg;
        s.chi2 += r * r;
    }
    return s;
}

// The zeta of least chi^2 on a log grid over (L / 1000, L), refined by golden section.
double best_zeta(const std::vector<ProfilePoint>& pts, double L, double theta_inf) {
    const int n = 400;
    const double lo = L * 1e-3, hi = L;
    double best_chi2 = std::numeric_limits<double>::infinity();
    int best_k = 0;
    for (int k = 0; k <= n; ++k) {
        const double z = lo * std::pow(hi / lo, double(k) / n);
        const double c = at_zeta(pts, L, theta_inf, z).chi2;
        if (c < best_chi2) best_chi2 = c, best_k = k;
    }
    double a = lo * std::pow(hi / lo, double(std::max(best_k - 1, 0)) / n);
    double b = lo * std::pow(hi / lo, double(std::min(best_k + 1, n)) / n);
    const double g = (std::sqrt(5.0) - 1) / 2;
    for (int it = 0; it < 80; ++it) {
        const double c = b - g * (b - a), d = a + g * (b - a);
        if (at_zeta(pts, L, theta_inf, c).chi2 < at_zeta(pts, L, theta_inf, d).chi2)
            b = d;
        else
            a = c;
    }
    return 0.5 * (a + b);
}

// Where chi^2 crosses `level` between zeta `inside` (below it) and `outside`, by bisection.
double crossing(const std::vector<ProfilePoint>& pts, double L, double theta_inf, double inside, double outside,
                double level) {
    for (int it = 0; it < 100; ++it) {
        const double mid = std::sqrt(inside * outside);
        (at_zeta(pts, L, theta_inf, mid).chi2 < level ? inside : outside) = mid;
    }
    return std::sqrt(inside * outside);
}

}  // namespace

AnchoredProfileFit fit_profile_anchored(const std::vector<ProfilePoint>& points, double L, double theta_inf,
                                        double theta_inf_err) {
    AnchoredProfileFit f;
    f.theta_inf_deg = theta_inf;
    f.theta_inf_err_deg = theta_inf_err;
    f.points = int(points.size());
    f.dof = f.points - 2;
    if (points.size() < 3 || !(L > 0) || !std::isfinite(theta_inf)) {
        f.note = "too few slices (" + std::to_string(points.size()) + ") or no anchor angle";
        return f;
    }
    for (const auto& p : points)
        if (!(p.err_deg > 0)) {
            f.note = "a slice without an error";
            return f;
        }
    f.zeta_m = best_zeta(points, L, theta_inf);
    const Slice s = at_zeta(points, L, theta_inf, f.zeta_m);
    f.chi2 = s.chi2;
    f.delta_theta_deg = s.delta_theta;
    f.delta_theta_err_deg = s.delta_theta_err;
    const double level = s.chi2 + 1;
    const double lo = L * 1e-3, hi = L;
    if (at_zeta(points, L, theta_inf, lo).chi2 < level || at_zeta(points, L, theta_inf, hi).chi2 < level) {
        f.note = "zeta is not bounded within the drum by these slices (chi^2 + 1 reaches L / 1000 or L)";
        return f;
    }
    f.zeta_low_m = crossing(points, L, theta_inf, f.zeta_m, lo, level);
    f.zeta_high_m = crossing(points, L, theta_inf, f.zeta_m, hi, level);
    double anchor_share = 0;
    if (theta_inf_err > 0) {
        const double up = best_zeta(points, L, theta_inf + theta_inf_err);
        const double down = best_zeta(points, L, theta_inf - theta_inf_err);
        anchor_share = 0.5 * std::abs(up - down);
    }
    const double own = 0.5 * (f.zeta_high_m - f.zeta_low_m);
    f.zeta_err_m = std::sqrt(own * own + anchor_share * anchor_share);
    f.ok = true;
    return f;
}

nlohmann::json anchored_profile_fit_json(const AnchoredProfileFit& f) {
    nlohmann::json j = {{"ok", f.ok},
                        {"anchored", true},
                        {"theta_inf_deg", f.theta_inf_deg},
                        {"theta_inf_err_deg", f.theta_inf_err_deg},
                        {"points", f.points},
                        {"dof", f.dof}};
    if (!f.ok) {
        j["note"] = f.note;
        return j;
    }
    j["delta_theta_deg"] = f.delta_theta_deg;
    j["delta_theta_err_deg"] = f.delta_theta_err_deg;
    j["zeta_m"] = f.zeta_m;
    j["zeta_err_m"] = f.zeta_err_m;
    j["zeta_chi2_plus_1_m"] = {f.zeta_low_m, f.zeta_high_m};
    j["chi2"] = f.chi2;
    return j;
}

}  // namespace repose

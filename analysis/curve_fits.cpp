#include "curve_fits.hpp"

#include <algorithm>
#include <cmath>

namespace repose {

double quadratic_model(double omega, const std::vector<double>& p) { return p[0] + p[1] * omega * omega; }
double arctan_model(double d, const std::vector<double>& p) { return p[0] + p[1] * std::atan(d / p[2]); }
double zeta_piecewise_model(double x, const std::vector<double>& p) { return p[0] + p[1] * std::max(0.0, x - p[2]); }
double log_trend_model(double x, const std::vector<double>& p, double x0) { return p[0] + p[1] * std::log10(x / x0); }

FitResult fit_rajchenbach(const Series& s, double theta_c) {
    std::vector<double> dy;
    for (double y : s.y) dy.push_back(y - theta_c);
    Model m = [](double omega, const std::vector<double>& p) { return p[0] * std::pow(omega, 1.0 / p[1]); };
    return fit_least_squares(m, {0.1, 0.8}, s.x, dy, s.err);
}

FitResult fit_rajchenbach_free(const Series& s) {
    FitResult best;
    if (s.x.empty()) return best;
    const double lo = *std::min_element(s.y.begin(), s.y.end()), hi = *std::max_element(s.y.begin(), s.y.end());
    const double x_hi = *std::max_element(s.x.begin(), s.x.end());
    Model m = [](double omega, const std::vector<double>& p) { return p[0] + p[1] * std::pow(omega, 1.0 / p[2]); };
    // The surface has long valleys in (Theta_c, m): start from several exponents, keep the best.
    for (double m0 : {0.5, 0.87, 1.5}) {
        const double tc0 = lo - 0.5 * (hi - lo);
        FitResult r = fit_least_squares(m, {tc0, (hi - tc0) / std::pow(x_hi, 1.0 / m0), m0}, s.x, s.y, s.err);
        if (r.value.size() == 3 && r.converged && (best.value.empty() || r.chi2 < best.chi2)) best = r;
    }
    return best;
}

FitResult fit_rajchenbach_loglog(const Series& s, double theta_c) {
    // log(Theta - Theta_c) = log a + (1/m) log Omega, unweighted; report m = 1/slope.
    std::vector<double> lx, ly;
    for (std::size_t i = 0; i < s.x.size(); ++i)
        if (s.y[i] > theta_c && s.x[i] > 0) {
            lx.push_back(std::log(s.x[i]));
            ly.push_back(std::log(s.y[i] - theta_c));
        }
    Model line = [](double x, const std::vector<double>& p) { return p[0] + x / p[1]; };
    return fit_least_squares(line, {0.0, 0.8}, lx, ly, {});
}

FitResult fit_quadratic(const Series& s) {
    return fit_least_squares(quadratic_model, {s.y.empty() ? 30.0 : s.y.front(), 0.01}, s.x, s.y, s.err);
}

FitResult fit_arctan(const Series& s) {
    double lo = *std::min_element(s.y.begin(), s.y.end()), hi = *std::max_element(s.y.begin(), s.y.end());
    double dmid = 0.5 * (s.x.front() + s.x.back());
    return fit_least_squares(arctan_model, {lo, (hi - lo) / 1.2, dmid}, s.x, s.y, s.err);
}

FitResult fit_log_trend(const Series& s, double x0) {
    Model m = [x0](double x, const std::vector<double>& p) { return log_trend_model(x, p, x0); };
    return fit_least_squares(m, {s.y.empty() ? 0.0 : s.y.front(), 0.0}, s.x, s.y, s.err);
}

FitResult fit_zeta_piecewise(const Series& s) {
    FitResult best;
    bool have = false;
    // The kink makes the surface non-smooth in dc: start from several kinks, keep the best.
    for (double dc : {0.05, 0.1, 0.14, 0.18}) {
        FitResult r = fit_least_squares(zeta_piecewise_model, {s.y.front(), 3.0, dc}, s.x, s.y, s.err);
        if (!r.value.empty() && (!have || r.chi2 < best.chi2)) {
            best = r;
            have = true;
        }
    }
    return best;
}

}  // namespace repose

// The paper's curve fits, each with parameter uncertainties.
#pragma once
#include <vector>

#include "least_squares.hpp"

namespace repose {

struct Series {
    std::vector<double> x, y, err;  // err may be empty (unweighted)
};

// Rajchenbach: Omega ~ |Theta - Theta_c|^m. With Theta_c given, fits
// Theta - Theta_c = a Omega^(1/m) by least squares in Theta (the measured quantity);
// params {a, m}.
FitResult fit_rajchenbach(const Series& omega_theta, double theta_c_deg);
// Theta_c free as well: Theta = Theta_c + a Omega^(1/m), weighted by the errors (all points:
// the threshold is fitted, not chosen); params {Theta_c, a, m}. Three parameters on a gently
// curved series can trade off: callers judge the errors before they trust the values.
FitResult fit_rajchenbach_free(const Series& omega_theta);
// The same from a straight line in log-log coordinates; params {log a, m}.
FitResult fit_rajchenbach_loglog(const Series& omega_theta, double theta_c_deg);
// Theta = Theta_c + alpha Omega^2; params {Theta_c, alpha}.
FitResult fit_quadratic(const Series& omega_theta);
// Theta(d) = a + b atan(d / d0); params {a, b, d0}.
FitResult fit_arctan(const Series& d_theta);
// zeta = alpha R (d <= d_c), alpha R + beta (d - d_c) (d > d_c), in units of R:
// zeta/R = alpha + beta max(0, d/R - dc/R); params {alpha, beta, dc_over_R}.
FitResult fit_zeta_piecewise(const Series& d_over_r_zeta_over_r);
// y = c + s log10(x / x0): a level and its change per decade of x, to test whether a quantity
// depends on x at all (the paper: zeta "did not vary" with Omega, g or rho). x0 is given so
// that c is the level at the points' centre and two fits over the same x share it;
// params {c, s}.
FitResult fit_log_trend(const Series& x_y, double x0);

// The models the fits above use, for drawing their curves.
double quadratic_model(double omega, const std::vector<double>& p);
double arctan_model(double d, const std::vector<double>& p);
double zeta_piecewise_model(double d_over_r, const std::vector<double>& p);
double log_trend_model(double x, const std::vector<double>& p, double x0);

}  // namespace repose

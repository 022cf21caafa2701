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
// The same from a straight line in log-log coordinates; params {log a, m}.
FitResult fit_rajchenbach_loglog(const Series& omega_theta, double theta_c_deg);
// Theta = Theta_c + alpha Omega^2; params {Theta_c, alpha}.
FitResult fit_quadratic(const Series& omega_theta);
// Theta(d) = a + b atan(d / d0); params {a, b, d0}.
FitResult fit_arctan(const Series& d_theta);
// zeta = alpha R (d <= d_c), alpha R + beta (d - d_c) (d > d_c), in units of R:
// zeta/R = alpha + beta max(0, d/R - dc/R); params {alpha, beta, dc_over_R}.
FitResult fit_zeta_piecewise(const Series& d_over_r_zeta_over_r);

// The models the fits above use, for drawing their curves.
double quadratic_model(double omega, const std::vector<double>& p);
double arctan_model(double d, const std::vector<double>& p);
double zeta_piecewise_model(double d_over_r, const std::vector<double>& p);

}  // namespace repose

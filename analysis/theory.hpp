// Theory the paper compares with.
//
// Zik et al. (paper Eqs. zik1-zik3): the surface y(x) of a half-filled drum obeys
//   y'^3 - y'^2 tan(Theta0) + y' + c Omega (y^2 + x^2 - R^2) = tan(Theta0),  tan(Theta0) = mu.
// At the centre (x = y = 0) Cardano gives, with 3 m = tan(Theta0),
//   y' = m + (B + sqrt(D))^(1/3) - (1/3 - m^2) / (B + sqrt(D))^(1/3),
//   B = m (1 + m^2) + c Omega R^2 / 2,  D = 3 (m^2 + 1/9)^2 + m (1 + m^2) c Omega R^2 + (c Omega R^2 / 2)^2.
// Two corrections to the paper as printed, both checked against its plotted theory curve
// (shared/reference/fig_fit.csv): the last term needs (1/3 - m^2), not (1/3 - m) (the
// printed form comes out about 7 degrees high), and c = 0.0111 is in s/cm^2 with Omega in
// rad/s, i.e. c = 111 s/m^2 (with s/m^2, c Omega R^2 ~ 3e-5 and the angle stays at Theta0).
#pragma once
#include <utility>
#include <vector>

namespace repose {

constexpr double kZikPaperC_s_m2 = 111.0;  // the paper's c = 0.0111 s/cm^2
constexpr double kZikPaperMu = 0.51;       // Theta0 = 27 deg

// Real root y' of the cubic for K = c Omega (R^2 - x^2 - y^2).
double zik_slope(double mu, double k_term);
// Theta at the drum centre, degrees.
double zik_theta_deg(double omega_rad_s, double radius_m, double c_s_m2 = kZikPaperC_s_m2, double mu = kZikPaperMu);
// The whole surface, integrated from the centre both ways (RK4) until it meets the wall.
std::vector<std::pair<double, double>> zik_surface(double omega_rad_s, double radius_m, double c_s_m2, double mu,
                                                   int steps_per_side = 200);

// The centrifugal transition, Omega_c ~ sqrt(sqrt(2) g / (R sin Theta0)) (rad/s).
double centrifugal_omega_c(double g_m_s2, double radius_m, double theta0_deg);

double rpm_to_rad_s(double rpm);

}  // namespace repose

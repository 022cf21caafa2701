// The end-cap profile law (the paper's Eq. "profile") fitted with Theta_inf fixed at an angle
// measured elsewhere (a periodic slab at the same conditions):
//   Theta(z) = theta_inf + dTheta (exp(-z / zeta) + exp(-(L - z) / zeta)),
// theta_inf given, dTheta and zeta fitted. Why: a half drum shortened to about 1 R holds the
// end cap and dTheta, but its middle stands above the long drum's Theta_inf, and the free
// three-parameter fit then returns a zeta 40 % short (data/studies/paper/README.md); with
// Theta_inf anchored the same slices give the long drum's zeta back.
// zeta's interval is where chi^2 (minimised over dTheta, which is linear) stays within 1 of
// its minimum, widened in quadrature by how far zeta moves when theta_inf moves by its error.
#pragma once
#include <nlohmann/json.hpp>
#include <vector>

#include "analysis/profile_fit.hpp"

namespace repose {

struct AnchoredProfileFit {
    bool ok = false;                                  // a minimum inside (0, L) with its chi^2 + 1 interval found
    double theta_inf_deg = 0, theta_inf_err_deg = 0;  // as given
    double delta_theta_deg = 0, delta_theta_err_deg = 0;
    double zeta_m = 0;
    double zeta_low_m = 0, zeta_high_m = 0;  // chi^2 + 1 interval from the profile alone
    double zeta_err_m = 0;                   // half that interval, with the anchor's share in quadrature
    double chi2 = 0;
    int points = 0, dof = 0;
    std::string note;  // why it is not ok
};

// As `repose fit --theta-inf-deg` prints it (the free fit's keys, and the interval).
nlohmann::json anchored_profile_fit_json(const AnchoredProfileFit& fit);

AnchoredProfileFit fit_profile_anchored(const std::vector<ProfilePoint>& points, double length_m, double theta_inf_deg,
                                        double theta_inf_err_deg);

}  // namespace repose

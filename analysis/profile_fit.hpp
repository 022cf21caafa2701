// The paper's end-cap profile (Eq. "profile"):
//   Theta(z) = Theta_inf + dTheta (exp(-z / zeta) + exp(-(L - z) / zeta))
// fitted by weighted least squares. zeta is reported only when the data constrain it.
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace repose {

struct ProfilePoint {
    double z_m, theta_deg, err_deg;
};

struct ProfileFit {
    bool ok = false;  // the fit ran and converged
    double theta_inf_deg = 0, theta_inf_err_deg = 0;
    double delta_theta_deg = 0, delta_theta_err_deg = 0;
    std::optional<double> zeta_m, zeta_err_m;  // empty when unconstrained
    double reduced_chi2 = 0;
    int points = 0, dof = 0;
    std::string zeta_note;  // why zeta is missing, if it is
    // False when zeta runs beyond the drum: Theta_inf and dTheta then trade off against
    // each other without bound and mean nothing on their own.
    bool amplitudes_meaningful = true;
};

ProfileFit fit_profile(const std::vector<ProfilePoint>& points, double length_m);
// The fit as result.json and `repose fit` print it (amplitudes null when meaningless).
nlohmann::json profile_fit_json(const ProfileFit& fit);
double profile_model(double z, double length_m, double theta_inf, double delta_theta, double zeta);

}  // namespace repose

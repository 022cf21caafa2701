#include "profile_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "least_squares.hpp"

namespace repose {

double profile_model(double z, double L, double theta_inf, double delta_theta, double zeta) {
    return theta_inf + delta_theta * (std::exp(-z / zeta) + std::exp(-(L - z) / zeta));
}

nlohmann::json profile_fit_json(const ProfileFit& f) {
    auto maybe = [](bool have, double v) { return have ? nlohmann::json(v) : nlohmann::json(nullptr); };
    const bool a = f.ok && f.amplitudes_meaningful;
    nlohmann::json j = {{"ok", f.ok},
                        {"points", f.points},
                        {"dof", f.dof},
                        {"theta_inf_deg", maybe(a, f.theta_inf_deg)},
                        {"theta_inf_err_deg", maybe(a, f.theta_inf_err_deg)},
                        {"delta_theta_deg", maybe(a, f.delta_theta_deg)},
                        {"delta_theta_err_deg", maybe(a, f.delta_theta_err_deg)},
                        {"reduced_chi2", maybe(f.ok, f.reduced_chi2)},
                        {"zeta_m", maybe(bool(f.zeta_m), f.zeta_m.value_or(0))},
                        {"zeta_err_m", maybe(bool(f.zeta_err_m), f.zeta_err_m.value_or(0))}};
    if (!f.zeta_note.empty()) j["zeta_note"] = f.zeta_note;
    return j;
}

ProfileFit fit_profile(const std::vector<ProfilePoint>& unsorted, double L) {
    std::vector<ProfilePoint> pts = unsorted;
    std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.z_m < b.z_m; });
    ProfileFit out;
    out.points = int(pts.size());
    if (pts.size() < 4) {
        out.zeta_note = "too few points (" + std::to_string(pts.size()) + ") for three parameters";
        return out;
    }
    std::vector<double> x, y, s;
    for (const auto& p : pts) {
        x.push_back(p.z_m);
        y.push_back(p.theta_deg);
        s.push_back(std::max(p.err_deg, 1e-9));
    }
    // zeta = L / (1 + exp(-u)) keeps it in (0, L): beyond L the two exponentials become a
    // parabola that trades Theta_inf against dTheta without end, and the fit would run off.
    // Several starts guard against the flat valley.
    auto zeta_of = [L](double u) { return L / (1.0 + std::exp(-u)); };
    auto u_of = [L](double zeta) { return -std::log(L / zeta - 1.0); };
    Model model = [L, zeta_of](double z, const std::vector<double>& p) {
        return profile_model(z, L, p[0], p[1], zeta_of(p[2]));
    };
    std::vector<double> sorted = y;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double middle = sorted[sorted.size() / 2];
    const double ends = 0.5 * (y.front() + y.back());
    FitResult best;
    bool have = false;
    for (double z0 : {L / 50, L / 15, L / 5, L / 2}) {
        FitResult r = fit_least_squares(model, {middle, ends - middle, u_of(z0)}, x, y, s);
        if (!r.value.empty() && (!have || r.chi2 < best.chi2)) {
            best = r;
            have = true;
        }
    }
    if (!have || !best.converged) {
        out.zeta_note = "the fit did not converge";
        return out;
    }
    out.ok = true;
    out.theta_inf_deg = best.value[0];
    out.theta_inf_err_deg = best.error[0];
    out.delta_theta_deg = best.value[1];
    out.delta_theta_err_deg = best.error[1];
    out.reduced_chi2 = best.reduced_chi2;
    out.dof = best.dof;
    const double zeta = zeta_of(best.value[2]);
    const double zeta_err = zeta * (1.0 - zeta / L) * best.error[2];  // d zeta / du
    char buf[200];
    if (std::abs(out.delta_theta_deg) < 2.0 * out.delta_theta_err_deg) {
        std::snprintf(buf, sizeof buf, "flat profile: dTheta = %.3g +- %.2g deg is not significant (< 2 sigma)",
                      out.delta_theta_deg, out.delta_theta_err_deg);
        out.zeta_note = buf;
    } else if (zeta > 0.5 * L) {
        std::snprintf(buf, sizeof buf, "zeta = %.3g m exceeds L/2 = %.3g m: the profile does not decay inside the drum",
                      zeta, 0.5 * L);
        out.zeta_note = buf;
        out.amplitudes_meaningful = false;
    } else if (!(zeta_err < 0.5 * zeta)) {
        std::snprintf(buf, sizeof buf, "zeta = %.3g m is unconstrained (relative error %.0f %% > 50 %%)", zeta,
                      100 * zeta_err / zeta);
        out.zeta_note = buf;
        out.amplitudes_meaningful = false;
    } else if (zeta < 0.5 * (x[1] - x[0])) {
        std::snprintf(buf, sizeof buf, "zeta = %.3g m is shorter than half the slice spacing: not resolved", zeta);
        out.zeta_note = buf;
    } else {
        out.zeta_m = zeta;
        out.zeta_err_m = zeta_err;
    }
    return out;
}

}  // namespace repose

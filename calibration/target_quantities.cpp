#include "target_quantities.hpp"

#include "results/run_result.hpp"

namespace repose {

namespace {

Measured of(const ResultEstimate& e) { return {e.value, e.err}; }

// The profile fit's numbers count only where the fit held (fit.ok).
Measured fitted(const RunResult& r, const ResultEstimate& e) { return r.fit.ok ? of(e) : Measured{}; }

}  // namespace

const std::vector<TargetQuantity>& target_quantities() {
    static const std::vector<TargetQuantity> q = {
        {"theta_middle_deg",
         "deg",
         "the dynamic angle of repose in the middle of the drum (a periodic slab's is Theta_inf)",
         {"theta_middle"},
         [](const RunResult& r) { return of(r.theta_middle_deg); }},
        {"theta_endcap_deg",
         "deg",
         "the angle in the slice at the end cap",
         {"theta_endcap"},
         [](const RunResult& r) { return of(r.theta_endcap_deg); }},
        {"delta_theta_deg",
         "deg",
         "Delta Theta of the fitted profile Theta(z)",
         {"profile"},
         [](const RunResult& rr) { return fitted(rr, rr.fit.delta_theta_deg); }},
        {"theta_inf_deg",
         "deg",
         "Theta_inf of the fitted profile",
         {"profile"},
         [](const RunResult& rr) { return fitted(rr, rr.fit.theta_inf_deg); }},
        {"zeta_m",
         "m",
         "the decay length zeta of the fitted profile",
         {"profile"},
         [](const RunResult& rr) { return fitted(rr, rr.fit.zeta_m); }},
        {"zeta_over_r",
         "",
         "zeta / R",
         {"profile"},
         [](const RunResult& rr) {
             const Measured z = fitted(rr, rr.fit.zeta_m);
             return Measured{rr.fit.zeta_over_r, z.error / rr.drum_radius_m};
         }},
    };
    return q;
}

const TargetQuantity* find_target_quantity(const std::string& name) {
    for (const auto& q : target_quantities())
        if (name == q.name) return &q;
    return nullptr;
}

std::string target_quantity_names() {
    std::string s;
    for (const auto& q : target_quantities()) s += (s.empty() ? "" : ", ") + std::string(q.name);
    return s;
}

}  // namespace repose

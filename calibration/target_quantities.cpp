#include "target_quantities.hpp"

#include "report/json_numbers.hpp"

namespace repose {

namespace {

Measured angle(const nlohmann::json& r, const char* key) { return {number_at(r, {key, "value"}), number_at(r, {key, "err"})}; }

// The profile fit's numbers count only where the fit held (fit.ok).
bool fit_ok(const nlohmann::json& r) { return r.contains("fit") && r["fit"].is_object() && r["fit"].value("ok", false); }
Measured fitted(const nlohmann::json& r, const char* value, const char* err) {
    if (!fit_ok(r)) return {};
    return {number_at(r, {"fit", value}), number_at(r, {"fit", err})};
}

}  // namespace

const std::vector<TargetQuantity>& target_quantities() {
    static const std::vector<TargetQuantity> q = {
        {"theta_middle_deg", "deg", "the dynamic angle of repose in the middle of the drum (a periodic slab's is Theta_inf)", {"theta_middle"},
         [](const nlohmann::json& r) { return angle(r, "theta_middle_deg"); }},
        {"theta_endcap_deg", "deg", "the angle in the slice at the end cap", {"theta_endcap"},
         [](const nlohmann::json& r) { return angle(r, "theta_endcap_deg"); }},
        {"delta_theta_deg", "deg", "Delta Theta of the fitted profile Theta(z)", {"profile"},
         [](const nlohmann::json& r) { return fitted(r, "delta_theta_deg", "delta_theta_err_deg"); }},
        {"theta_inf_deg", "deg", "Theta_inf of the fitted profile", {"profile"},
         [](const nlohmann::json& r) { return fitted(r, "theta_inf_deg", "theta_inf_err_deg"); }},
        {"zeta_m", "m", "the decay length zeta of the fitted profile", {"profile"},
         [](const nlohmann::json& r) { return fitted(r, "zeta_m", "zeta_err_m"); }},
        {"zeta_over_r", "", "zeta / R", {"profile"},
         [](const nlohmann::json& r) {
             const Measured z = fitted(r, "zeta_m", "zeta_err_m");
             const double R = number_at(r, {"scene", "drum", "radius_m"});
             return Measured{number_at(r, {"fit", "zeta_over_r"}), z.error / R};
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

#include "describe.hpp"

#include "engine/contact_constants.hpp"

namespace repose {

namespace {

// What every law derives: the bed, the contacts' duration, the step, the overlaps to expect.
nlohmann::json shared_derived_json(const Engine& e) {
    const ContactConstants& c = e.constants();
    return {{"particles", e.size()},
            {"mean_diameter_m", e.mean_diameter_m()},
            {"contact_time_s",
             {{"pair", c.contact_time_pair_s},
              {"wall", c.contact_time_wall_s},
              {"smallest_pair", c.contact_time_min_pair_s}}},
            {"dt_s", c.dt_s},
            {"dt_over_contact_time", c.dt_over_contact_time},
            {"stability_dt_s", c.stability_dt_s},
            {"expected_max_overlap",
             {{"impact_speed_m_s", c.impact_speed_m_s},
              {"pair_fraction_of_radii_sum", c.expected_max_overlap_pair},
              {"wall_fraction_of_radius", c.expected_max_overlap_wall}}},
            {"notes", c.notes}};
}

// Hertz-Mindlin's numbers: the same keys where they mean the same, its own where not.
nlohmann::json hertz_mindlin_json(const Engine& e) {
    const ContactConstants& c = e.constants();
    const HertzMindlinConstants& h = c.hertz;
    nlohmann::json rolling = {{"model", h.rolling == RollingModel::none       ? "none"
                                        : h.rolling == RollingModel::constant ? "constant"
                                                                              : "epsd"},
                              {"friction_pp", h.mu_r_pp},
                              {"friction_pw", h.mu_r_pw}};
    if (h.rolling == RollingModel::epsd) rolling["damping_ratio"] = h.rolling_damping_ratio;
    nlohmann::json j = shared_derived_json(e);
    j.update({
        {"law", "hertz_mindlin"},
        {"effective_modulus_pa", h.e_star_pa},
        {"effective_shear_modulus_pa", h.g_star_pa},
        {"tangent_stiffness_at_deepest_overlap_n_m", {{"normal", c.k_n}, {"tangential", c.k_s}}},
        {"rayleigh_time_s", c.rayleigh_time_s},
        {"integrator", "velocity Verlet (kick-drift-kick) for v and omega; dashpots see the half-step velocity"},
        {"damping",
         {{"a_pp", h.continuous_damping_pp},
          {"a_pw", h.continuous_damping_pw},
          {"a_pp_discrete", h.damping_pp},
          {"a_pw_discrete", h.damping_pw}}},
        {"rolling_resistance", rolling},
    });
    return j;
}

void print_hertz_mindlin(const Engine& e, std::FILE* out) {
    const ContactConstants& c = e.constants();
    const HertzMindlinConstants& h = c.hertz;
    std::fprintf(out, "repose: %zu grains, mean d = %.4g m; Hertz-Mindlin on rotating grains; force kernel %s\n",
                 e.size(), e.mean_diameter_m(), kernel_name(e.kernel()));
    std::fprintf(out,
                 "repose: E* = %.4g Pa, G* = %.4g Pa; e_pp = %.3g (damping a = %.4f, %.4f after the dt correction), "
                 "e_pw = %.3g (a = %.4f, %.4f); "
                 "rolling resistance %s (mu_r %.3g pp, %.3g pw)\n",
                 h.e_star_pa, h.g_star_pa, e.scene().contact.restitution_pp, h.continuous_damping_pp, h.damping_pp,
                 e.scene().contact.restitution_pw, h.continuous_damping_pw, h.damping_pw,
                 h.rolling == RollingModel::none       ? "none"
                 : h.rolling == RollingModel::constant ? "constant"
                                                       : "epsd",
                 h.mu_r_pp, h.mu_r_pw);
    std::fprintf(out,
                 "repose: contact time at %.3g m/s: pair %.4g s, wall %.4g s (smallest pair %.4g s); dt = %.4g s = "
                 "t_c/%.1f = %.3g of the Rayleigh time (stability bound %.4g s)\n",
                 c.impact_speed_m_s, c.contact_time_pair_s, c.contact_time_wall_s, c.contact_time_min_pair_s, c.dt_s,
                 1.0 / c.dt_over_contact_time, c.dt_s / c.rayleigh_time_s, c.stability_dt_s);
    std::fprintf(
        out, "repose: expected max overlap at %.3g m/s impacts: %.3g %% of r_i + r_j (pairs), %.3g %% of r (walls)\n",
        c.impact_speed_m_s, 100 * c.expected_max_overlap_pair, 100 * c.expected_max_overlap_wall);
    for (const auto& note : c.notes) std::fprintf(out, "repose: note: %s\n", note.c_str());
}

}  // namespace

nlohmann::json derived_json(const Engine& e) {
    const ContactConstants& c = e.constants();
    if (c.law == ContactLaw::hertz_mindlin) return hertz_mindlin_json(e);
    const double m_mean = grain_mass(e.mean_diameter_m(), e.scene().grains.density_kg_m3);
    nlohmann::json j = shared_derived_json(e);
    j.update({
        {"stiffness_n_m", c.k_n},
        {"wall_spring_n_m", c.k_s},
        {"integrator", "velocity Verlet (kick-drift-kick); dashpots see the half-step velocity"},
        {"damping",
         {{"zeta_pp", c.zeta_pp},
          {"zeta_pw", c.zeta_pw},
          {"zeta_pp_discrete", c.zeta_pp_discrete},
          {"zeta_pw_discrete", c.zeta_pw_discrete},
          {"gamma_n_pp_kg_s", c.pair.normal(0.5 * m_mean)},
          {"gamma_n_pw_kg_s", c.wall.normal(m_mean)},
          {"gamma_t_pp_kg_s", c.pair.tangential(0.5 * m_mean)}}},
    });
    return j;
}

void print_constants(const Engine& e, std::FILE* out) {
    const ContactConstants& c = e.constants();
    if (c.law == ContactLaw::hertz_mindlin) return print_hertz_mindlin(e, out);
    std::fprintf(out, "repose: %zu grains, mean d = %.4g m; force kernel %s\n", e.size(), e.mean_diameter_m(),
                 kernel_name(e.kernel()));
    std::fprintf(out,
                 "repose: k_n = %.4g N/m, k_s = %.4g N/m; e_pp = %.3g (zeta %.4f, %.4f after the dt correction), "
                 "e_pw = %.3g (zeta %.4f, %.4f)\n",
                 c.k_n, c.k_s, e.scene().contact.restitution_pp, c.zeta_pp, c.zeta_pp_discrete,
                 e.scene().contact.restitution_pw, c.zeta_pw, c.zeta_pw_discrete);
    std::fprintf(out,
                 "repose: contact time pair %.4g s, wall %.4g s (smallest pair %.4g s); dt = %.4g s = t_c/%.1f "
                 "(stability bound %.4g s)\n",
                 c.contact_time_pair_s, c.contact_time_wall_s, c.contact_time_min_pair_s, c.dt_s,
                 1.0 / c.dt_over_contact_time, c.stability_dt_s);
    std::fprintf(
        out, "repose: expected max overlap at %.3g m/s impacts: %.3g %% of r_i + r_j (pairs), %.3g %% of r (walls)\n",
        c.impact_speed_m_s, 100 * c.expected_max_overlap_pair, 100 * c.expected_max_overlap_wall);
    for (const auto& note : c.notes) std::fprintf(out, "repose: note: %s\n", note.c_str());
}

}  // namespace repose

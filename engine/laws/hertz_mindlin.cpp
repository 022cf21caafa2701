#include "hertz_mindlin.hpp"

#include <stdexcept>
#include <string>

#include "../config_error.hpp"
#include "../contact_constants.hpp"
#include "../units.hpp"

namespace repose {

namespace {

// Classical RK4 on (x, x') with the clamp; h is small against the collision's duration
// (about 3.2), and the x^1/4 at first touch costs accuracy only in its first steps.
HertzCollision integrate(double a) {
    const double c = a * std::sqrt(1.5);
    auto accel = [c](double x, double v) {
        if (x <= 0.0) return 0.0;
        const double f = std::pow(x, 1.5) + c * std::pow(x, 0.25) * v;
        return f > 0.0 ? -f : 0.0;
    };
    const double h = 2e-4;
    double x = 0.0, v = 1.0, t = 0.0, deepest = 0.0;
    while (t < 1e3) {
        const double k1x = v, k1v = accel(x, v);
        const double k2x = v + 0.5 * h * k1v, k2v = accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
        const double k3x = v + 0.5 * h * k2v, k3v = accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
        const double k4x = v + h * k3v, k4v = accel(x + h * k3x, v + h * k3v);
        const double x1 = x + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
        const double v1 = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
        if (x1 <= 0.0 && t > 0.0) {
            // Out of contact within this step: the grains coast (the force is clamped at zero
            // near the end), so the exit speed is v1 and the crossing is linear in time.
            const double frac = x / (x - x1);
            return {-v1, t + frac * h, deepest};
        }
        x = x1;
        v = v1;
        t += h;
        deepest = std::max(deepest, x);
        if (v <= 0.0 && accel(x, v) == 0.0 && x > 0.0) {
            // Stuck apart from the force, drifting out at v: the time to reach zero overlap.
            if (v == 0.0) return {0.0, 1e3, deepest};
            return {-v, t + x / -v, deepest};
        }
    }
    return {0.0, t, deepest};
}

}  // namespace

HertzCollision hertz_collision(double a) { return integrate(a); }

double hertz_damping_for_restitution(double e) {
    if (!(e > 0.0 && e <= 1.0)) throw std::invalid_argument("restitution " + std::to_string(e) + " outside (0, 1]");
    if (e == 1.0) return 0.0;
    double lo = 0.0, hi = 1.0;
    while (integrate(hi).restitution > e) hi *= 2.0;  // e(a) falls with a
    for (int it = 0; it < 48; ++it) {
        const double mid = 0.5 * (lo + hi);
        (integrate(mid).restitution > e ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

double hertz_discrete_restitution(double a, double h) {
    const double c = a * std::sqrt(1.5);
    auto accel = [c](double x, double v) {
        if (x <= 0.0) return 0.0;
        const double f = std::pow(x, 1.5) + c * std::pow(x, 0.25) * v;
        return f > 0.0 ? -f : 0.0;
    };
    constexpr int kPhases = 16;
    double sum = 0.0;
    for (int p = 0; p < kPhases; ++p) {
        double x = -(p + 0.5) / kPhases * h, v = 1.0, acc = 0.0;
        bool touched = false;
        for (int k = 0; k < 1000000; ++k) {
            const double v_half = v + 0.5 * h * acc;
            x += h * v_half;
            acc = accel(x, v_half);
            v = v_half + 0.5 * h * acc;
            touched = touched || x > 0.0;
            if (touched && x <= 0.0) break;
        }
        sum += -v;
    }
    return sum / kPhases;
}

double calibrate_hertz_damping(double e, double h) {
    if (e == 1.0) return 0.0;
    double lo = 0.0, hi = 2.0 * hertz_damping_for_restitution(e);
    while (hertz_discrete_restitution(hi, h) > e) hi *= 2.0;
    for (int it = 0; it < 40; ++it) {
        const double mid = 0.5 * (lo + hi);
        (hertz_discrete_restitution(mid, h) > e ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

namespace {

std::string num(double v) { return constant_text(v); }

// The collision's time and overlap scales (see HertzCollision) for one kind of contact.
struct HertzScales {
    double time_s, overlap_m;
};
HertzScales scales(double e_star, double r_eff, double m_eff, double v0) {
    const double k = 4.0 / 3.0 * e_star * std::sqrt(r_eff);
    const double overlap = std::pow(m_eff * v0 * v0 / k, 0.4);
    return {overlap / v0, overlap};
}

}  // namespace

void derive_hertz_mindlin_constants(const PhysicsScene& scene, double d_min, double d_mean, double d_max,
                                    ContactConstants& k) {
    const ContactSpec& spec = scene.contact;
    const HertzMindlinSpec& hm = spec.hertz;
    HertzMindlinConstants& c = k.hertz;
    const double nu = hm.poisson_ratio;
    c.e_star_pa = hm.youngs_modulus_pa / (2.0 * (1.0 - nu * nu));
    c.g_star_pa = hm.youngs_modulus_pa / (4.0 * (2.0 - nu) * (1.0 + nu));
    c.continuous_damping_pp = hertz_damping_for_restitution(spec.restitution_pp);
    c.continuous_damping_pw = hertz_damping_for_restitution(spec.restitution_pw);
    c.mu_pp = k.mu_pp = spec.friction_pp;
    c.mu_pw = k.mu_pw = spec.friction_pw;
    c.rolling = hm.rolling;
    c.mu_r_pp = hm.rolling_friction_pp;
    c.mu_r_pw = hm.rolling_friction_pw;
    c.rolling_damping_ratio = hm.rolling_damping_ratio;

    const double rho = scene.grains.density_kg_m3;
    const double m_min = grain_mass(d_min, rho), m_mean = grain_mass(d_mean, rho), m_max = grain_mass(d_max, rho);
    const double g = norm(scene.gravity_m_s2);
    const double omega = rad_s_from_rpm(std::abs(scene.drum.omega_rpm));
    k.impact_speed_m_s = std::sqrt(2.0 * g * 2.0 * scene.drum.radius_m) + omega * scene.drum.radius_m;
    for (const auto& p : scene.particles) k.impact_speed_m_s = std::max(k.impact_speed_m_s, 2.0 * norm(p.velocity_m_s));
    // A scene at rest (no gravity, no motion) still needs a time step: the speed of a grain
    // falling one diameter at 1 g stands in.
    const double v0 = std::max(k.impact_speed_m_s, std::sqrt(2.0 * 9.81 * d_min));

    const HertzCollision pp = hertz_collision(c.continuous_damping_pp), pw = hertz_collision(c.continuous_damping_pw);
    const HertzScales min_pair = scales(c.e_star_pa, 0.25 * d_min, 0.5 * m_min, v0);
    const HertzScales mean_pair = scales(c.e_star_pa, 0.25 * d_mean, 0.5 * m_mean, v0);
    const HertzScales mean_wall = scales(c.e_star_pa, 0.5 * d_mean, m_mean, v0);
    k.contact_time_min_pair_s = pp.duration * min_pair.time_s;
    k.contact_time_pair_s = pp.duration * mean_pair.time_s;
    k.contact_time_wall_s = pw.duration * mean_wall.time_s;

    // The stiffest moment: the smallest pair at its deepest overlap. Tangentially the contact
    // point moves against 1/m_i + 1/m_j + r_i^2/I_i + r_j^2/I_j = 3.5 / m* for a pair alike.
    const double deepest = pp.max_overlap * min_pair.overlap_m;
    const double root = std::sqrt(0.25 * d_min * deepest);
    const double s_n = 2.0 * c.e_star_pa * root, s_t = 8.0 * c.g_star_pa * root;
    const double omega_max = std::sqrt(std::max(s_n, 3.5 * s_t) / (0.5 * m_min));
    k.k_n = s_n;
    k.k_s = s_t;
    const double h_limit =
        stability_limit_h(std::min(0.99, 0.5 * std::max(c.continuous_damping_pp, c.continuous_damping_pw)), 0.0);
    k.stability_dt_s = h_limit / omega_max;
    if (scene.time.dt_s) {
        k.dt_s = *scene.time.dt_s;
        if (k.dt_s > k.stability_dt_s)
            throw ConfigError("time.dt_s = " + num(k.dt_s) + ": expected at most " + num(k.stability_dt_s) +
                              " s, the stability bound of velocity Verlet for the stiffest Hertz contact (contact "
                              "time " +
                              num(k.contact_time_min_pair_s) + " s at " + num(v0) + " m/s impacts)");
    } else {
        k.dt_s = k.contact_time_min_pair_s / *scene.time.steps_per_contact;
    }
    k.dt_over_contact_time = k.dt_s / k.contact_time_min_pair_s;
    // The dt correction, for the mean grain's pair and wall contacts at the impact speed: a
    // slower impact lasts longer (t_c ~ v^-1/5) and is resolved by more steps.
    c.damping_pp = calibrate_hertz_damping(spec.restitution_pp, k.dt_s / mean_pair.time_s);
    c.damping_pw = calibrate_hertz_damping(spec.restitution_pw, k.dt_s / mean_wall.time_s);

    const HertzScales max_pair = scales(c.e_star_pa, 0.25 * d_max, 0.5 * m_max, v0);
    const HertzScales max_wall = scales(c.e_star_pa, 0.5 * d_max, m_max, v0);
    k.expected_max_overlap_pair = pp.max_overlap * max_pair.overlap_m / d_max;
    k.expected_max_overlap_wall = pw.max_overlap * max_wall.overlap_m / (0.5 * d_max);

    // Rayleigh waves cross a grain in T_R; dense packings want dt well below it.
    const double shear_modulus = hm.youngs_modulus_pa / (2.0 * (1.0 + nu));
    k.rayleigh_time_s = M_PI * 0.5 * d_min * std::sqrt(rho / shear_modulus) / (0.1631 * nu + 0.8766);
    if (k.dt_s > 0.3 * k.rayleigh_time_s)
        k.notes.push_back("dt is " + num(k.dt_s / k.rayleigh_time_s) +
                          " of the Rayleigh time of the smallest grain: dense beds want dt below 0.3 of it");
    add_resolution_notes(k);
}

}  // namespace repose

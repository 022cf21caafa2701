#include "contact_constants.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "laws/linear_dashpot.hpp"
#include "config_error.hpp"
#include "units.hpp"

namespace repose {

std::string constant_text(double x) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.4g", x);
    return buf;
}

namespace {
std::string num(double x) { return constant_text(x); }
}  // namespace

void add_resolution_notes(ContactConstants& k) {
    if (k.dt_over_contact_time > 1.0 / 10.0)
        k.notes.push_back(
            "dt is " + num(k.dt_over_contact_time) +
            " of the contact time: contacts are resolved by few steps; forces and restitution lose accuracy");
    if (k.expected_max_overlap_pair > 0.01)
        k.notes.push_back("expected overlaps reach " + num(100 * k.expected_max_overlap_pair) +
                          " % of the sum of radii: the contacts are soft for this scene");
}

double grain_mass(double diameter_m, double density_kg_m3) {
    return density_kg_m3 * kPi / 6.0 * diameter_m * diameter_m * diameter_m;
}

ClampedOscillator clamped_oscillator(double zeta) {
    double s = std::sqrt(1.0 - zeta * zeta);
    double theta = std::atan2(2.0 * zeta * s, 2.0 * zeta * zeta - 1.0);
    if (zeta == 0.0) theta = kPi;
    ClampedOscillator c;
    c.restitution = std::exp(-zeta * theta / s);
    c.duration_omega0 = theta / s;
    c.overlap_duration_omega0 = theta / s + 2.0 * zeta;
    c.max_overlap_omega0 = std::exp(-zeta * std::acos(zeta) / s);
    return c;
}

double min_clamped_restitution() { return clamped_oscillator(0.999).restitution; }

double zeta_for_restitution(double restitution) {
    if (restitution >= 1.0) return 0.0;
    double lo = 0.0, hi = 0.999;
    if (clamped_oscillator(hi).restitution > restitution) return -1.0;
    for (int it = 0; it < 100; ++it) {
        double mid = 0.5 * (lo + hi);
        (clamped_oscillator(mid).restitution > restitution ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

DiscreteCollision discrete_collision(double zeta, double h, double phase) {
    // Units: m_eff = 1, k_n = 1 (omega0 = 1), approach speed 1. The sequence is the
    // engine's: half kick, drift, force from (x, half-step v), half kick. The contact
    // lasts from the overlap's zero crossing to the normal force's return to zero (the
    // clamp), both interpolated within the step.
    const double gamma = 2.0 * zeta;
    double overlap = -phase * h, rate = 1.0, accel = 0.0;  // rate = d(overlap)/dt = -v_n
    double t = 0.0, t_start = -1.0, t_end = -1.0, max_overlap = 0.0;
    double raw_before = 0.0;
    for (int step = 0; step < 100000; ++step) {
        double rate_half = rate + 0.5 * h * accel;
        double before = overlap;
        overlap += h * rate_half;
        t += h;
        double f = overlap > 0.0 ? normal_force(1.0, gamma, overlap, -rate_half, h) : 0.0;
        accel = -f;
        rate = rate_half + 0.5 * h * accel;
        double raw = overlap + gamma * rate;  // the unclamped force at the full step
        if (overlap > 0.0 && t_start < 0.0) {
            t_start = t - h * overlap / (overlap - before);
            raw_before = raw;
        } else if (t_start >= 0.0) {
            if (raw <= 0.0 || overlap <= 0.0) {
                t_end = t - h * std::max(-raw, 0.0) / (raw_before - raw);
                if (overlap <= 0.0 && raw > 0.0) t_end = t - h * overlap / (overlap - before);
                // Coast until apart: the restitution is the separation speed.
                while (overlap > 0.0) {
                    overlap += h * rate;
                }
                break;
            }
            raw_before = raw;
        }
        max_overlap = std::max(max_overlap, overlap);
    }
    return {-rate, t_end - t_start, max_overlap};
}

double calibrate_zeta(double restitution, double h) {
    auto averaged = [h](double zeta) {
        const int phases = 16;
        double sum = 0;
        for (int k = 0; k < phases; ++k) sum += discrete_collision(zeta, h, (k + 0.5) / phases).restitution;
        return sum / phases;
    };
    double lo = 0.0, hi = 0.95;
    if (averaged(lo) <= restitution) return 0.0;  // undamped already loses that much
    if (averaged(hi) > restitution) return -1.0;
    for (int it = 0; it < 50; ++it) {
        double mid = 0.5 * (lo + hi);
        (averaged(mid) > restitution ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

double stability_limit_h(double zeta, double zeta_t) {
    auto stable = [&](double h) {
        // State (x, v, a) of x'' = -x - 2 zeta x' under the engine's scheme.
        Eigen::Matrix3d m;
        // v_h = v + h/2 a ; x1 = x + h v_h ; a1 = -x1 - 2 zeta v_h ; v1 = v_h + h/2 a1
        Eigen::Vector3d vh(0, 1, 0.5 * h);
        Eigen::Vector3d x1 = Eigen::Vector3d(1, 0, 0) + h * vh;
        Eigen::Vector3d a1 = -x1 - 2.0 * zeta * vh;
        Eigen::Vector3d v1 = vh + 0.5 * h * a1;
        m.row(0) = x1.transpose();
        m.row(1) = v1.transpose();
        m.row(2) = a1.transpose();
        double rho = m.eigenvalues().cwiseAbs().maxCoeff();
        // The viscous tangential force alone: v <- v (1 - 2 zeta_t h) per step.
        return rho <= 1.0 + 1e-12 && 2.0 * zeta_t * h < 2.0;
    };
    double lo = 0.0, hi = 4.0;
    for (int it = 0; it < 60; ++it) {
        double mid = 0.5 * (lo + hi);
        (stable(mid) ? lo : hi) = mid;
    }
    return lo;
}

ContactConstants derive_contact_constants(const PhysicsScene& scene, double d_min, double d_mean, double d_max) {
    const ContactSpec& c = scene.contact;
    ContactConstants k;
    k.law = c.law;
    if (c.law == ContactLaw::hertz_mindlin) {
        derive_hertz_mindlin_constants(scene, d_min, d_mean, d_max, k);
        return k;
    }
    const double rho = scene.grains.density_kg_m3;
    const double m_min = grain_mass(d_min, rho), m_mean = grain_mass(d_mean, rho), m_max = grain_mass(d_max, rho);

    k.zeta_pp = zeta_for_restitution(c.restitution_pp);
    k.zeta_pw = zeta_for_restitution(c.restitution_pw);
    const double e_floor = min_clamped_restitution();
    if (k.zeta_pp < 0)
        throw ConfigError("contact.restitution_pp = " + num(c.restitution_pp) + ": expected at least " +
                          num(e_floor + 0.005) + " (a linear spring-dashpot that never pulls cannot dissipate more)");
    if (k.zeta_pw < 0)
        throw ConfigError("contact.restitution_pw = " + num(c.restitution_pw) + ": expected at least " +
                          num(e_floor + 0.005) + " (a linear spring-dashpot that never pulls cannot dissipate more)");

    const ClampedOscillator pp = clamped_oscillator(k.zeta_pp), pw = clamped_oscillator(k.zeta_pw);
    if (c.stiffness_n_m) {
        k.k_n = *c.stiffness_n_m;
    } else {
        // t_c of the mean grain pair: t_c = T(zeta) / omega0, omega0^2 = k_n / m_eff.
        double omega0 = pp.duration_omega0 / *c.contact_time_s;
        k.k_n = 0.5 * m_mean * omega0 * omega0;
    }
    k.k_s = k.k_n / c.normal_to_wall_spring_ratio;
    k.mu_pp = c.friction_pp;
    k.mu_pw = c.friction_pw;

    auto omega0 = [&](double m_eff) { return std::sqrt(k.k_n / m_eff); };
    k.contact_time_min_pair_s = pp.duration_omega0 / omega0(0.5 * m_min);
    k.contact_time_pair_s = pp.duration_omega0 / omega0(0.5 * m_mean);
    k.contact_time_wall_s = pw.duration_omega0 / omega0(m_mean);

    const double h_limit = stability_limit_h(std::max(k.zeta_pp, k.zeta_pw), c.tangential_damping_ratio);
    k.stability_dt_s = h_limit / omega0(0.5 * m_min);
    if (scene.time.dt_s) {
        k.dt_s = *scene.time.dt_s;
        if (k.dt_s > k.stability_dt_s)
            throw ConfigError("time.dt_s = " + num(k.dt_s) + ": expected at most " + num(k.stability_dt_s) +
                              " s, the stability bound of velocity Verlet for the stiffest contact (contact time " +
                              num(k.contact_time_min_pair_s) + " s, omega0 dt must stay below " + num(h_limit) + ")");
    } else {
        k.dt_s = k.contact_time_min_pair_s / *scene.time.steps_per_contact;
    }
    k.dt_over_contact_time = k.dt_s / k.contact_time_min_pair_s;

    // Tabulate the dashpots over the reduced masses that occur.
    auto build = [&](DampingTable& table, double m_lo, double m_hi, double restitution, const char* key) {
        const int nodes = (m_hi > m_lo * (1 + 1e-12)) ? 33 : 1;
        table.m_lo = m_lo;
        table.inv_step = nodes > 1 ? (nodes - 1) / (m_hi - m_lo) : 0.0;
        table.gamma_n.assign(nodes, 0.0);
        table.gamma_t.assign(nodes, 0.0);
        for (int i = 0; i < nodes; ++i) {
            double m = nodes > 1 ? m_lo + i * (m_hi - m_lo) / (nodes - 1) : m_lo;
            double h = k.dt_s * omega0(m);
            double zeta = calibrate_zeta(restitution, h);
            if (zeta < 0)
                throw ConfigError(std::string(key) + " = " + num(restitution) +
                                  ": cannot be reached at dt = " + num(k.dt_s) + " s (omega0 dt = " + num(h) +
                                  "); expected a smaller time.dt_s or more time.steps_per_contact");
            table.gamma_n[i] = 2.0 * zeta * std::sqrt(k.k_n * m);
            table.gamma_t[i] = 2.0 * c.tangential_damping_ratio * std::sqrt(k.k_n * m);
        }
    };
    build(k.pair, 0.5 * m_min, 0.5 * m_max, c.restitution_pp, "contact.restitution_pp");
    build(k.wall, m_min, m_max, c.restitution_pw, "contact.restitution_pw");
    k.zeta_pp_discrete = k.pair.normal(0.5 * m_mean) / (2.0 * std::sqrt(k.k_n * 0.5 * m_mean));
    k.zeta_pw_discrete = k.wall.normal(m_mean) / (2.0 * std::sqrt(k.k_n * m_mean));

    // Overlap estimate: a grain falling across the drum diameter onto the bed or wall,
    // plus the wall speed. The largest grains overlap most relative to their size.
    const double g = norm(scene.gravity_m_s2);
    const double omega = rad_s_from_rpm(std::abs(scene.drum.omega_rpm));
    k.impact_speed_m_s = std::sqrt(2.0 * g * 2.0 * scene.drum.radius_m) + omega * scene.drum.radius_m;
    for (const auto& p : scene.particles) k.impact_speed_m_s = std::max(k.impact_speed_m_s, 2.0 * norm(p.velocity_m_s));
    k.expected_max_overlap_pair = k.impact_speed_m_s / omega0(0.5 * m_max) * pp.max_overlap_omega0 / d_max;
    k.expected_max_overlap_wall = k.impact_speed_m_s / omega0(m_max) * pw.max_overlap_omega0 / (0.5 * d_max);
    add_resolution_notes(k);
    return k;
}

}  // namespace repose

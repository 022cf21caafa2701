// Hertz-Mindlin with a tangential spring, on grains that rotate, with rolling resistance
// ("hertz_mindlin"): the law of LIGGGHTS' hertz/history and Lethe's hertz_mindlin_limit_force,
// for drum users who calibrate rolling friction to stand in for aspherical grains. Walls are
// of the grains' material, of infinite radius and mass, rotating with the drum.
//
// Symbols, as the code names them (pairs; for a wall r_j = 0, R* = r_i, m* = m_i, omega_j = the drum's):
//   delta, n, v_rel      as in engine/contact_geometry.hpp (n from the partner towards i)
//   R* = r_i r_j / (r_i + r_j),  m* = m_i m_j / (m_i + m_j)
//   E* = E / (2 (1 - nu^2)),  G* = E / (4 (2 - nu)(1 + nu))     (two bodies of one material)
//   S_n = 2 E* sqrt(R* delta),  S_t = 8 G* sqrt(R* delta)         (normal and tangential stiffness)
//   v_c = v_rel - (r_i omega_i + r_j omega_j) x n                 (velocity at the contact point)
//   v_n = v_c . n,  v_t = v_c - v_n n
// Normal:      F_n = max(0, (2/3) S_n delta - a sqrt(m* S_n) v_n)  [= (4/3) E* sqrt(R*) delta^3/2 ...]
//              a from the restitution target: the damped Hertz collision, integrated once
//              (hertz_damping_for_restitution), gives e whatever the impact speed.
// Tangential:  xi <- xi turned into the tangent plane (length kept) + v_t dt
//              F_t = -S_t xi - a sqrt(m* S_t) v_t;  if |F_t| > mu F_n: F_t <- mu F_n F_t/|F_t|, xi <- -F_t/S_t
// Torques:     tau_i = -r_i n x F_t,  tau_j = -r_j n x F_t   (F_t acts on i, -F_t on j)
// Rolling:     w = (omega_i - omega_j) less its component along n (rolling, not twisting)
//   constant:  M = -min(mu_r R* F_n, I_r |w| / dt) w/|w|   (never reverses w within a step)
//   epsd:      k_r = 2.25 S_n mu_r^2 R*^2;  M_k <- M_k turned into the tangent plane - k_r w dt,
//              |M_k| <= mu_r R* F_n;  M = M_k - eta_r 2 sqrt(I_r k_r) w while below that limit
//              (Ai, Chen, Rotter and Ooi 2011, model C; Lethe's "epsd")
//   I_r = 1 / (1/(I_i + m_i r_i^2) + 1/(I_j + m_j r_j^2)),  I = (2/5) m r^2
//   tau_i += M, tau_j -= M.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "../contact_geometry.hpp"
#include "../drum_walls.hpp"
#include "../grains.hpp"
#include "../pair_memory.hpp"
#include "../physics_scene.hpp"

namespace repose {

struct ContactConstants;

struct HertzMindlinConstants {
    double e_star_pa = 0, g_star_pa = 0;
    double damping_pp = 0, damping_pw = 0;  // a above, as the step loop uses it (the dt correction)
    double continuous_damping_pp = 0, continuous_damping_pw = 0;  // a of the continuous collision
    double mu_pp = 0, mu_pw = 0;
    RollingModel rolling = RollingModel::none;
    double mu_r_pp = 0, mu_r_pw = 0;
    double rolling_damping_ratio = 0;  // eta_r (epsd)
};

// The damped Hertz collision in units where m* = v0 = 1 and (4/3) E* sqrt(R*) = 1:
// x'' = -x^3/2 - a sqrt(3/2) x^1/4 x', the force clamped at zero. Its restitution, its duration
// and its deepest overlap in those units (times scale with (m*^2 / (R* E*^2 v0))^1/5, overlaps
// with (m* v0^2 / ((4/3) E* sqrt(R*)))^2/5).
struct HertzCollision {
    double restitution, duration, max_overlap;
};
HertzCollision hertz_collision(double a);
// a for restitution e in (0, 1]; throws std::invalid_argument outside it.
double hertz_damping_for_restitution(double e);
// The same collision under the engine's velocity Verlet at step h (in those units), the force
// seeing the half-step velocity, averaged over 16 phases at which contact begins; and the a
// that makes that average e. The step lags the dashpot: uncorrected, e_pp = 0.56 came out
// 0.551 at t_c/20.
double hertz_discrete_restitution(double a, double h);
double calibrate_hertz_damping(double e, double h);

// Fills `out` (dt, contact times, expected overlaps, notes, out.hertz) from the scene's
// hertz_mindlin targets; throws ConfigError naming the key for targets it cannot honour.
void derive_hertz_mindlin_constants(const PhysicsScene& scene, double d_min_m, double d_mean_m, double d_max_m,
                                    ContactConstants& out);

// One contact, pair or wall, as the formulas above: xi and m_k are its memory.
struct HertzMindlinInput {
    const ContactGeometry& g;
    double r_i, r_j, r_eff, m_eff, rolling_inertia;
    Vec3 omega_i, omega_j;
    double e_star, g_star, damping, mu, mu_r, eta_r, dt;
    RollingModel rolling;
};

inline Vec3 turned_into_plane(Vec3 v, Vec3 n) {
    const double before2 = norm2(v);
    if (before2 == 0.0) return v;
    v -= dot(v, n) * n;
    const double after2 = norm2(v);
    return after2 > 0.0 ? std::sqrt(before2 / after2) * v : Vec3{};
}

inline Vec3 rolling_torque(const HertzMindlinInput& in, double s_n, double f_n, Vec3& m_k) {
    const Vec3 n = in.g.normal;
    Vec3 w = in.omega_i - in.omega_j;
    w -= dot(w, n) * n;
    const double limit = in.mu_r * in.r_eff * f_n;
    if (in.rolling == RollingModel::constant) {
        const double speed = std::sqrt(norm2(w));
        if (speed == 0.0) return {};
        return -(std::min(limit, in.rolling_inertia * speed / in.dt) / speed) * w;
    }
    const double k_r = 2.25 * s_n * in.mu_r * in.mu_r * in.r_eff * in.r_eff;
    m_k = turned_into_plane(m_k, n) - (k_r * in.dt) * w;
    const double m2 = norm2(m_k);
    if (m2 > limit * limit) {
        m_k = (limit / std::sqrt(m2)) * m_k;
        return m_k;
    }
    return m_k - (in.eta_r * 2.0 * std::sqrt(in.rolling_inertia * k_r)) * w;
}

inline ContactForce hertz_mindlin_contact(const HertzMindlinInput& in, Vec3& xi, Vec3& m_k) {
    const ContactGeometry& g = in.g;
    const Vec3 n = g.normal;
    const double root = std::sqrt(in.r_eff * g.overlap);
    const double s_n = 2.0 * in.e_star * root, s_t = 8.0 * in.g_star * root;
    const Vec3 v_c = g.v_rel - cross(in.r_i * in.omega_i + in.r_j * in.omega_j, n);
    const double v_n = dot(v_c, n);
    const double f_n = std::max(0.0, (2.0 / 3.0) * s_n * g.overlap - in.damping * std::sqrt(in.m_eff * s_n) * v_n);
    const Vec3 v_t = v_c - v_n * n;
    xi = turned_into_plane(xi, n) + in.dt * v_t;
    Vec3 f_t = -s_t * xi - (in.damping * std::sqrt(in.m_eff * s_t)) * v_t;
    const double f_t2 = norm2(f_t), cap = in.mu * f_n;
    if (f_t2 > cap * cap) {
        f_t = (cap / std::sqrt(f_t2)) * f_t;
        xi = (-1.0 / s_t) * f_t;
    }
    const Vec3 lever = cross(n, f_t);
    ContactForce out{f_n * n + f_t, -in.r_i * lever, -in.r_j * lever};
    if (in.rolling != RollingModel::none && in.mu_r > 0.0) {
        const Vec3 m = rolling_torque(in, s_n, f_n, m_k);
        out.torque_i += m;
        out.torque_j -= m;
    }
    return out;
}

// The law as the force loop calls it: memory per neighbour-list entry (pairs) and per grain
// and wall slot.
struct HertzMindlinLaw {
    static constexpr bool rotates = true;
    static constexpr bool pair_memory = true;
    static constexpr bool branch_free_pairs = false;

    const HertzMindlinConstants* c;
    double dt;
    Vec3 omega_wall;
    const Vec3* omega;
    const double* inv_inertia;
    Vec3* pair_spring;
    Vec3* pair_rolling;
    Vec3* wall_spring[kWallSlots];
    Vec3* wall_rolling[kWallSlots];

    ContactForce pair(const PairContact& p) const {
        const double m_i = 1.0 / p.inv_m_i, m_j = 1.0 / p.inv_m_j;
        const double turn_i = 1.0 / inv_inertia[p.i] + m_i * p.r_i * p.r_i;
        const double turn_j = 1.0 / inv_inertia[p.j] + m_j * p.r_j * p.r_j;
        const HertzMindlinInput in{p.g,
                                   p.r_i,
                                   p.r_j,
                                   p.r_i * p.r_j / (p.r_i + p.r_j),
                                   1.0 / (p.inv_m_i + p.inv_m_j),
                                   1.0 / (1.0 / turn_i + 1.0 / turn_j),
                                   omega[p.i],
                                   omega[p.j],
                                   c->e_star_pa,
                                   c->g_star_pa,
                                   c->damping_pp,
                                   c->mu_pp,
                                   c->mu_r_pp,
                                   c->rolling_damping_ratio,
                                   dt,
                                   c->rolling};
        return hertz_mindlin_contact(in, pair_spring[p.entry], pair_rolling[p.entry]);
    }
    // Written only when a contact ends: most entries of a list never touch.
    void pair_apart(std::uint32_t entry) const {
        if (norm2(pair_spring[entry]) != 0.0) pair_spring[entry] = {};
        if (norm2(pair_rolling[entry]) != 0.0) pair_rolling[entry] = {};
    }

    ContactForce wall(const WallContact& w) const {
        const double m_i = 1.0 / w.inv_m_i;
        const HertzMindlinInput in{w.g,
                                   w.r_i,
                                   0.0,
                                   w.r_i,
                                   m_i,
                                   1.0 / inv_inertia[w.i] + m_i * w.r_i * w.r_i,
                                   omega[w.i],
                                   omega_wall,
                                   c->e_star_pa,
                                   c->g_star_pa,
                                   c->damping_pw,
                                   w.frictionless ? 0.0 : c->mu_pw,
                                   w.frictionless ? 0.0 : c->mu_r_pw,
                                   c->rolling_damping_ratio,
                                   dt,
                                   c->rolling};
        return hertz_mindlin_contact(in, wall_spring[w.slot][w.i], wall_rolling[w.slot][w.i]);
    }
    void wall_apart(std::size_t i, int slot) const {
        if (norm2(wall_spring[slot][i]) != 0.0) wall_spring[slot][i] = {};
        if (norm2(wall_rolling[slot][i]) != 0.0) wall_rolling[slot][i] = {};
    }
};

inline HertzMindlinLaw hertz_mindlin_law(const HertzMindlinConstants& c, double dt, double omega_wall_rad_s,
                                         Grains& grains, PairMemory& pairs) {
    return {&c,
            dt,
            {0.0, 0.0, omega_wall_rad_s},
            grains.angular_velocity.data(),
            grains.inv_inertia.data(),
            pairs.spring.data(),
            pairs.rolling.data(),
            {grains.wall_spring[0].data(), grains.wall_spring[1].data()},
            {grains.wall_rolling[0].data(), grains.wall_rolling[1].data()}};
}

}  // namespace repose

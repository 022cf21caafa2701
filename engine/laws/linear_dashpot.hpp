// The contact law of Dury et al., Eqs. 1-3 ("linear_dashpot", the paper's and the default),
// written once for grain pairs and grain-wall contacts; its grains do not rotate. A wall is a
// partner of infinite mass and radius, so a wall contact is a pair contact whose partner never
// moves in response (its velocity at the contact point is the rigid rotation of the drum).
//
// Symbols, as the code names them:
//   overlap  delta = r_i + r_j - |x_i - x_j|       (pair)
//            delta = r_i - (distance of x_i to the wall)  (wall)
//   normal   n, unit vector from the partner towards grain i
//   v_rel    v_i - v_partner(contact point)
//   v_n      v_rel . n  (negative while approaching);  v_t = v_rel - v_n n
//   k_n      normal spring (the paper's Y~, N/m)
//   gamma_n  normal dashpot, 2 zeta sqrt(k_n m_eff), zeta from the restitution target
//   gamma_t  pair tangential dashpot, ratio * 2 sqrt(k_n m_eff)
//   k_s      wall tangential spring, k_n / 3.1
//   xi       wall tangential spring elongation, kept per grain and per wall
//
// Normal force on i (Eq. 1):       F_n = max(0, k_n delta - gamma_n v_n*)   (never attractive)
//   v_n* = v_n, except in a step only partly in contact (delta < |v_n| dt) where the
//   dashpot sees |v_n*| = delta / dt: it then acts for the fraction of the step the
//   grains really overlapped. Without this the dashpot's jump at first touch is
//   sampled with a first-order error, and restitution varies by +-2 % with the phase
//   at which a contact starts (measured at dt = t_c/20).
// Pair tangential (Eq. 2):         F_t = -min(gamma_t |v_t|, mu F_n) v_t / |v_t|
// Wall tangential (Eq. 3):         xi <- xi projected on the tangent plane (length kept) + v_t dt
//                                  F_t = -k_s xi;  if |F_t| > mu_w F_n: xi <- xi mu_w F_n / (k_s |xi|)
// Force on i: F_n n + F_t; the partner gets the opposite (walls absorb it).
#pragma once
#include <algorithm>
#include <cmath>

#include "../contact_constants.hpp"
#include "../contact_geometry.hpp"
#include "../drum_walls.hpp"
#include "../grains.hpp"

namespace repose {

[[gnu::always_inline]] inline double normal_force(double k_n, double gamma_n, double overlap, double v_n, double dt) {
    const double v_cap = overlap / dt;
    const double v_seen = v_n > v_cap ? v_cap : (v_n < -v_cap ? -v_cap : v_n);
    double f = k_n * overlap - gamma_n * v_seen;
    return f > 0.0 ? f : 0.0;
}

// Eq. 2: viscous tangential force on i, capped by Coulomb: the dashpot's gamma_t, or the
// sliding contact's mu F_n / |v_t| where that is smaller. A min, not a branch: which regime a
// contact is in is a coin toss in a large bed, and a mispredicted branch there cost more
// (5 % of a 29,000-grain step) than the square root and division that a branch on squares
// spared the viscous contacts. At v_t = 0 the quotient is inf or NaN and min keeps gamma_t.
[[gnu::always_inline]] inline Vec3 viscous_tangential_force(Vec3 v_t, double gamma_t, double mu, double f_n) {
    const double sliding = mu * f_n / std::sqrt(norm2(v_t));
    return -std::min(gamma_t, sliding) * v_t;
}

// Eq. 3: static-friction spring on i; updates the stored elongation xi in place.
[[gnu::always_inline]] inline Vec3 spring_tangential_force(Vec3& xi, Vec3 n, Vec3 v_t, double dt, double k_s, double mu,
                                                           double f_n) {
    // Keep xi in the tangent plane as the normal turns, preserving its length.
    double before2 = norm2(xi);
    if (before2 > 0.0) {
        xi -= dot(xi, n) * n;
        double after2 = norm2(xi);
        if (after2 > 0.0) xi = std::sqrt(before2 / after2) * xi;
    }
    xi += dt * v_t;
    Vec3 f = -k_s * xi;
    double f2 = norm2(f), cap = mu * f_n;
    if (f2 > cap * cap) {
        double s = cap / std::sqrt(f2);
        xi = s * xi;
        f = s * f;
    }
    return f;
}

// Grain-grain contact (Eqs. 1 and 2). Returns the force on i.
[[gnu::always_inline]] inline Vec3 pair_contact_force(const ContactGeometry& g, double k_n, double gamma_n,
                                                      double gamma_t, double mu, double dt, double& f_n_out) {
    double v_n = dot(g.v_rel, g.normal);
    double f_n = normal_force(k_n, gamma_n, g.overlap, v_n, dt);
    f_n_out = f_n;
    Vec3 v_t = g.v_rel - v_n * g.normal;
    return f_n * g.normal + viscous_tangential_force(v_t, gamma_t, mu, f_n);
}

// Grain-wall contact (Eqs. 1 and 3). Returns the force on i; xi is the stored spring.
[[gnu::always_inline]] inline Vec3 wall_contact_force(const ContactGeometry& g, double k_n, double gamma_n, double k_s,
                                                      double mu_w, double dt, Vec3& xi, double& f_n_out) {
    double v_n = dot(g.v_rel, g.normal);
    double f_n = normal_force(k_n, gamma_n, g.overlap, v_n, dt);
    f_n_out = f_n;
    Vec3 v_t = g.v_rel - v_n * g.normal;
    return f_n * g.normal + spring_tangential_force(xi, g.normal, v_t, dt, k_s, mu_w, f_n);
}

// The law as the force loop calls it (engine/force_loop.cpp; always inlined, so that it takes
// the kernel's target): the pair dashpots from one constant
// (monodisperse grains) or the table over reduced masses, the wall spring xi per grain and slot.
template <bool monodisperse>
struct LinearDashpotLaw {
    static constexpr bool rotates = false;
    static constexpr bool pair_memory = false;
    static constexpr bool branch_free_pairs = true;  // a pair's force can run in a vector lane

    double k_n, k_s, mu_pp, mu_pw, dt;
    double gamma_n0, gamma_t0;
    const double *table_n, *table_t;  // DampingTable::padded
    std::size_t table_size;
    double m_lo, inv_step;
    const DampingTable* wall_damping;
    Vec3* wall_spring[kWallSlots];

    [[gnu::always_inline]] Vec3 pair(const PairContact& p) const {
        double gamma_n = gamma_n0, gamma_t = gamma_t0;
        if constexpr (!monodisperse) {
            const double m_eff = 1.0 / (p.inv_m_i + p.inv_m_j);
            gamma_n = DampingTable::lookup_branchless(table_n, table_size, m_lo, inv_step, m_eff);
            gamma_t = DampingTable::lookup_branchless(table_t, table_size, m_lo, inv_step, m_eff);
        }
        double f_n;
        return pair_contact_force(p.g, k_n, gamma_n, gamma_t, mu_pp, dt, f_n);
    }
    void pair_apart(std::uint32_t) const {}

    // The mirror cap (z = L of a half drum) is frictionless: grains slide along the symmetry
    // plane as they would past their mirror images.
    [[gnu::always_inline]] Vec3 wall(const WallContact& w) const {
        const double m_i = 1.0 / w.inv_m_i;
        double f_n;
        return wall_contact_force(w.g, k_n, wall_damping->normal(m_i), k_s, w.frictionless ? 0.0 : mu_pw, dt,
                                  wall_spring[w.slot][w.i], f_n);
    }
    [[gnu::always_inline]] void wall_apart(std::size_t i, int slot) const {
        Vec3& xi = wall_spring[slot][i];
        if (norm2(xi) != 0.0) xi = {};  // written only when a contact ends
    }
};

template <bool monodisperse>
LinearDashpotLaw<monodisperse> linear_dashpot_law(const ContactConstants& c, const std::vector<double>& padded_n,
                                                  const std::vector<double>& padded_t, Grains& grains) {
    return {c.k_n,
            c.k_s,
            c.mu_pp,
            c.mu_pw,
            c.dt_s,
            c.pair.gamma_n.front(),
            c.pair.gamma_t.front(),
            padded_n.data(),
            padded_t.data(),
            c.pair.gamma_n.size(),
            c.pair.m_lo,
            c.pair.inv_step,
            &c.wall,
            {grains.wall_spring[0].data(), grains.wall_spring[1].data()}};
}

}  // namespace repose

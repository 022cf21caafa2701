// From the scene's physical targets (stiffness or contact time, restitution, friction) to
// the constants the step loop uses (spring, dashpots, dt), and the numbers the engine
// prints about them. The laws themselves are in engine/laws/; this file derives the paper's
// (linear_dashpot) and what every law shares, and hands Hertz-Mindlin to its own file.
#pragma once
#include <algorithm>
#include <string>
#include <vector>

#include "laws/hertz_mindlin.hpp"
#include "physics_scene.hpp"

namespace repose {

// The continuous linear spring-dashpot with the no-attraction clamp, for damping ratio
// zeta = gamma_n / (2 sqrt(k_n m_eff)), in closed form (underdamped, zeta < 1):
//   theta* = atan2(2 zeta sqrt(1 - zeta^2), 2 zeta^2 - 1)   (phase where F_n returns to zero)
//   e = exp(-zeta theta* / sqrt(1 - zeta^2)),  t_c = theta* / (omega0 sqrt(1 - zeta^2)),
//   after t_c the grains coast apart at e v0 from delta(t_c), overlapping 2 zeta / omega0 longer;
//   delta_max = (v0 / omega0) exp(-zeta acos(zeta) / sqrt(1 - zeta^2)).
struct ClampedOscillator {
    double restitution;
    double duration_omega0;          // t_c * omega0: while the force acts
    double overlap_duration_omega0;  // while the grains overlap: t_c + coasting out, = (theta*/s + 2 zeta)/omega0
    double max_overlap_omega0;       // delta_max * omega0 / v0
};
ClampedOscillator clamped_oscillator(double zeta);
// The smallest restitution the clamped linear model reaches (at zeta -> 1), about 0.135.
double min_clamped_restitution();
double zeta_for_restitution(double restitution);

// The same collision integrated by the engine's velocity Verlet at h = omega0 dt, with
// the contact starting at a fraction `phase` of a step. Returns the restitution.
struct DiscreteCollision {
    double restitution;
    double duration_omega0;
    double max_overlap_omega0;
};
DiscreteCollision discrete_collision(double zeta, double h, double phase);
// zeta that makes the discrete collision's restitution, averaged over entry phases,
// equal the target (corrects velocity Verlet's lag in the dashpot). <0 when impossible.
double calibrate_zeta(double restitution, double h);
// Largest h = omega0 dt for which the linear velocity-Verlet map with dashpot zeta
// (and a tangential dashpot of ratio zeta_t) is stable.
double stability_limit_h(double zeta, double zeta_t);

// gamma_n and gamma_t as functions of the contact's reduced mass, tabulated over the
// scene's range of masses (one entry for monodisperse grains).
struct DampingTable {
    double m_lo = 0, inv_step = 0;
    std::vector<double> gamma_n, gamma_t;
    double normal(double m_eff) const { return lookup(gamma_n, m_eff); }
    double tangential(double m_eff) const { return lookup(gamma_t, m_eff); }

    // The same lookup without branches, equal to lookup() bit for bit, for tables of two or
    // more entries: what a vectorised loop can run. `padded` is the table with its last entry
    // repeated once more (n + 1 values), so that no load depends on a select (a masked gather):
    // below the table uc = at = 0 and an exact zero is added to g[0]; above it at = n - 1 and
    // the weight is 0. The index is an int: vector units convert a double to int32 in one
    // instruction, to size_t only with a branch (uc lies in [0, n - 1]: the same truncation).
    static double lookup_branchless(const double* padded, std::size_t n, double m_lo, double inv_step, double m_eff) {
        const double u = (m_eff - m_lo) * inv_step;
        const double top = double(n - 1);
        const double uc = std::min(std::max(u, 0.0), top);  // +-0 below the table: the same value
        const int at = static_cast<int>(uc);
        return padded[at] + (uc - double(at)) * (padded[at + 1] - padded[at]);
    }
    // The table as lookup_branchless() reads it.
    static std::vector<double> padded(const std::vector<double>& g) {
        std::vector<double> p = g;
        p.push_back(g.back());
        return p;
    }

private:
    double lookup(const std::vector<double>& g, double m_eff) const {
        if (g.size() == 1) return g[0];
        double u = (m_eff - m_lo) * inv_step;
        if (u <= 0) return g.front();
        std::size_t i = static_cast<std::size_t>(u);
        if (i + 1 >= g.size()) return g.back();
        double f = u - double(i);
        return g[i] + f * (g[i + 1] - g[i]);
    }
};

struct ContactConstants {
    ContactLaw law = ContactLaw::linear_dashpot;
    // linear_dashpot: the normal and wall-tangential springs. hertz_mindlin: the tangent
    // stiffnesses S_n and S_t of the smallest pair at its expected deepest overlap.
    double k_n = 0, k_s = 0;
    double mu_pp = 0, mu_pw = 0;
    double dt_s = 0;
    double dt_over_contact_time = 0;
    double stability_dt_s = 0;  // linear stability limit for the stiffest contact
    // Contact durations of the continuous model: for the smallest pair (which sets dt),
    // the mean grain's pair, and the mean grain on a wall.
    double contact_time_min_pair_s = 0, contact_time_pair_s = 0, contact_time_wall_s = 0;
    double zeta_pp = 0, zeta_pw = 0;                    // continuous-model damping ratios
    double zeta_pp_discrete = 0, zeta_pw_discrete = 0;  // what the step loop uses (mean grain)
    double impact_speed_m_s = 0;                        // the speed the overlap estimate assumes
    double expected_max_overlap_pair = 0;               // delta_max / (r_i + r_j), largest grains
    double expected_max_overlap_wall = 0;               // delta_max / r_i, largest grain on a wall
    DampingTable pair, wall;                            // linear_dashpot
    HertzMindlinConstants hertz;                        // hertz_mindlin
    double rayleigh_time_s = 0;                         // hertz_mindlin: a Rayleigh wave across the smallest grain
    std::vector<std::string> notes;                     // printed by the command
};

double grain_mass(double diameter_m, double density_kg_m3);

// Throws ConfigError (naming the key) for targets the explicit integrator cannot honour.
ContactConstants derive_contact_constants(const PhysicsScene& scene, double d_min_m, double d_mean_m, double d_max_m);
// What every law's constants are warned of: a contact resolved by few steps, soft contacts.
void add_resolution_notes(ContactConstants& k);
// A derived constant in a message: 4 significant digits.
std::string constant_text(double x);

}  // namespace repose

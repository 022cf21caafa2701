// The physics of a scene: the drum, the grains, their contacts, gravity, the time step, the
// fill and the phases, every number in SI units. It is what the engine is built from and all
// it reads; the rest of a scene (what to measure, what to write and draw) is scene/scene.hpp's,
// which extends this struct. scene/scene_json.cpp checks and fills it from JSON.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vec3.hpp"

namespace repose {

struct DrumSpec {
    double radius_m = 0.035;  // inner radius R of the cylinder
    double length_m = 0.206;  // axial length L, end caps at z = 0 and z = L
    double omega_rpm = 20.0;  // rotation speed about +z during transient and measure
    // "caps": end caps at z = 0 and L (the paper's drum). "periodic": no caps, the axis wraps
    // round, a slab of an infinitely long drum: for scenes that need only the middle angle.
    // "mirror": the cap at z = L is frictionless and stands for the symmetry plane of a drum
    // 2L long: half the drum for a symmetric end-cap profile.
    // "auto" (the default) picks the cheapest of the three that gives what analysis.needs asks
    // for: a periodic slab of 8 grain diameters when only the middle angle is needed, half the
    // drum when the profile need not tell the two caps apart, else the whole drum.
    bool periodic_axis = false;
    bool mirror_axis = false;
    // How the boundary was chosen ("" when the scene named it) and the length of the drum the
    // modelled one stands for (the scene's L before "auto" shortened it).
    std::string auto_choice;
    double requested_length_m = 0.0;
};

enum class SpreadType { none, uniform, normal };

struct GrainSpec {
    double diameter_m = 0.0025;     // mean diameter d
    double density_kg_m3 = 1300.0;  // rho (mustard seeds)
    SpreadType spread = SpreadType::none;
    double half_width_m = 0.0;    // uniform: d in [d - w, d + w]
    double std_m = 0.0;           // normal: standard deviation
    double truncate_sigma = 2.0;  // normal: draws beyond this many sigma are redrawn
    double min_diameter_m() const;
    double max_diameter_m() const;
};

// The contact laws (engine/laws/): the paper's Eqs. 1-3, or Hertz-Mindlin on rotating grains.
enum class ContactLaw { linear_dashpot, hertz_mindlin };
enum class RollingModel { none, constant, epsd };

struct HertzMindlinSpec {
    double youngs_modulus_pa = 1.0e7;  // E of grains and walls (soft, as DEM practice runs it)
    double poisson_ratio = 0.3;        // nu
    RollingModel rolling = RollingModel::none;
    double rolling_friction_pp = 0.0;    // mu_r, grain on grain
    double rolling_friction_pw = 0.0;    // mu_r, grain on wall
    double rolling_damping_ratio = 0.3;  // eta_r of the epsd model's viscous part
};

struct ContactSpec {
    ContactLaw law = ContactLaw::linear_dashpot;
    HertzMindlinSpec hertz;  // read only when law is hertz_mindlin
    // linear_dashpot: exactly one of the two stiffness targets is set by the user; the other is
    // derived.
    std::optional<double> stiffness_n_m = 6.0e4;  // k_n, the paper's Y~ read as N/m (Eq. 1)
    std::optional<double> contact_time_s;         // pair contact duration for the mean grain
    double restitution_pp = 0.56;
    double restitution_pw = 0.77;
    double friction_pp = 0.2;  // mu   (Eq. 2 cap)
    double friction_pw = 0.4;  // mu_w (Eq. 3 cap)
    // gamma_s = ratio * 2 sqrt(k_n m_eff): 1 is critical damping of the tangential motion.
    double tangential_damping_ratio = 1.0;
    double normal_to_wall_spring_ratio = 3.1;  // k_n / k_s (paper: Y~/k_s = 3.1)
};

struct TimeSpec {
    std::optional<double> steps_per_contact = 20.0;  // dt = t_c / n
    std::optional<double> dt_s;                      // or an explicit dt
};

struct FillSpec {
    double fraction = 0.5;          // bed volume / drum volume ("half-filled")
    double packing_fraction = 0.6;  // solid fraction assumed to turn fraction into a grain count
    std::string from_bed;           // a settled bed (snapshot .vtp) to start from instead
};

struct ExplicitParticle {
    Vec3 position_m;
    Vec3 velocity_m_s;
    double diameter_m = 0;
};

struct PhaseSpec {
    double settle_max_s = 1.0;
    double settle_rms_speed_m_s = 0.0;  // 0: derived, 1 % of sqrt(g d)
    double transient_rev = 1.0;         // the defaults are the "balanced" preset's (presets.cpp)
    double measure_rev = 2.0;
    // An accuracy-driven run (phases.length "accuracy"): transient_rev and measure_rev are the
    // phases' floors and these their ceilings; the run's hooks end each phase between the two
    // (engine/run_phases.hpp). 0: fixed lengths.
    double transient_max_rev = 0.0;
    double measure_max_rev = 0.0;
    bool accuracy_driven() const { return transient_max_rev > 0.0 || measure_max_rev > 0.0; }
};

struct PhysicsScene {
    std::uint64_t seed = 1;
    DrumSpec drum;
    GrainSpec grains;
    ContactSpec contact;
    Vec3 gravity_m_s2{0.0, -9.81, 0.0};
    TimeSpec time;
    FillSpec fill;
    std::vector<ExplicitParticle> particles;  // non-empty: no filling, used as given
    PhaseSpec phases;

    bool explicit_particles() const { return !particles.empty(); }
};

// The settle phase ends below this rms speed: the scene's, or 1 % of sqrt(g d) for mean
// diameter d when it leaves it 0.
double settle_rms_threshold_m_s(const PhysicsScene& scene, double mean_diameter_m);

}  // namespace repose

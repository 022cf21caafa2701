// The resolved scene: every number in SI units, every default filled in.
// It is what a JSON scene becomes after scene_json.cpp has checked it, and what
// result.json echoes. The engine reads nothing else.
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

struct ContactSpec {
    // Exactly one of the two stiffness targets is set by the user; the other is derived.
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
};

// An image series or video that the renderer makes from the snapshot stream during the
// run (render/render_observer.hpp). Plain data: the engine never draws.
struct RenderRequest {
    std::string view = "endcap";  // endcap, middle, 3d, profile
    int width_px = 1280, height_px = 720;
    std::string images = "last";  // "every" snapshot, the "last" one, or "none"
    bool video = false;           // an H.264 MP4 of every snapshot
    double fps = 10;
    bool caption = true;
};

struct OutputSpec {
    double snapshot_interval_s = 0.0;  // 0: derived, a tenth of a revolution
    bool snapshots = true;
    bool settled_bed = true;
    std::vector<RenderRequest> renders;
};

// How the angle meter reads the bed (analysis/angle_meter.hpp).
// A window of the measurement measured on its own (analysis.windows), for the study of
// what a shorter averaging window, a longer transient or another slice width would give.
struct AnalysisWindow {
    std::string name;            // its results: DIR/windows/<name>.json
    double skip_rev = 0.0;       // revolutions of the measurement skipped first
    double window_rev = 0.0;     // revolutions it spans; 0: to the end of the measurement
    double slice_width_m = 0.0;  // 0: the scene's slice width
};

struct AnalysisSpec {
    double slice_width_m = 0.0;   // 0: derived, 2 mean diameters
    double column_width_m = 0.0;  // 0: derived, 1 mean diameter
    double chord_fraction = 0.6;  // central part of the surface chord used by the line fit
    double s_shape_threshold_deg = 5.0;
    bool enabled = true;
    // What the scene needs measured; drum.axial_boundary "auto" models only that.
    bool needs_theta_middle = true;
    bool needs_theta_endcap = true;
    bool needs_profile = true;    // Theta(z) and its fit (zeta)
    bool needs_both_caps = true;  // each end cap on its own (else a symmetric profile will do)
    std::vector<AnalysisWindow> windows;
};

struct Scene {
    std::string name = "scene";
    std::string preset = "balanced";  // engine/presets.hpp: fast, balanced, accurate
    std::string material;             // engine/materials.hpp: a built-in material, "" for none
    std::uint64_t seed = 1;
    DrumSpec drum;
    GrainSpec grains;
    ContactSpec contact;
    Vec3 gravity_m_s2{0.0, -9.81, 0.0};
    TimeSpec time;
    FillSpec fill;
    std::vector<ExplicitParticle> particles;  // non-empty: no filling, used as given
    PhaseSpec phases;
    OutputSpec output;
    AnalysisSpec analysis;

    bool explicit_particles() const { return !particles.empty(); }
};

}  // namespace repose

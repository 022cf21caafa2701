// result.json as its readers see it. `repose run` writes the file (app/run_command.cpp); every
// reader (figures, the tradeoff figure, calibration targets, the cache check) reads it through
// read_run_result(), so the paths into the file live here and nowhere else: a renamed key
// breaks this file's test, not a figure at run time.
#pragma once
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace repose {

// The format `repose run` writes as result_version. A file without one is format 1 (written
// before the key existed, the same shape); a newer format than this build reads is refused.
constexpr int kResultVersion = 1;

struct ResultEstimate {
    double value = NAN, err = NAN;
};

struct ResultFit {
    bool present = false, ok = false;
    ResultEstimate theta_inf_deg, delta_theta_deg, zeta_m;
    double zeta_over_r = NAN;
    double length_m = NAN;    // the length the profile law was fitted over (2L for half a drum)
    std::string zeta_note;    // why zeta is missing, when it is
    nlohmann::json document;  // as written, for echoes
};

struct ResultRender {
    std::string view;
    std::vector<std::string> files;  // relative to the run directory
};

struct RunResult {
    bool present = false;  // false: no result (a failed or missing run); every number NaN
    int version = 0;
    std::string repose_version, git_revision, scene_hash;
    nlohmann::json scene;  // the resolved scene's echo
    double drum_radius_m = NAN;
    // Numbers as written (integers stay integers in echoes), null when absent.
    nlohmann::json particles, simulated_s, steps;
    double stiffness_n_m = NAN, dt_over_contact_time = NAN, slice_width_m = NAN;
    ResultEstimate theta_endcap_deg, theta_middle_deg;
    ResultFit fit;
    nlohmann::json regime;    // a string, or null (no angle, or no analysis)
    nlohmann::json warnings;  // an array
    bool has_profile = false;
    struct ProfilePoint {
        double z_m, theta_deg, err_deg;
    };
    std::vector<ProfilePoint> profile_raw;
    std::vector<ResultRender> renders;
    // What the run cost on its machine (result.json "cost"): not physics, but the report's
    // cost table quotes it.
    double particle_steps_per_second = NAN;
    nlohmann::json phase_wall_seconds;  // {"settle": s, ...}, null when absent
    // A window of a kept run's snapshots (`repose measure`'s angles.json, the same keys as a
    // result.json plus these): which revolutions it averaged and its slice width.
    struct Window {
        bool present = false;
        double skip_rev = 0, length_rev = NAN;  // NaN length: to the end
        double slice_width_m = NAN;
    } window;

    double particles_number() const { return particles.is_number() ? particles.get<double>() : NAN; }
    double steps_number() const { return steps.is_number() ? steps.get<double>() : NAN; }
    std::string regime_text() const { return regime.is_string() ? regime.get<std::string>() : std::string(); }
};

// null (a failed run) gives a RunResult with present = false. Throws std::runtime_error for a
// result of a newer format than this build reads.
RunResult read_run_result(const nlohmann::json& document);

// Why `document` is not a result.json `repose run` writes (its required keys and their types),
// or "" when it is.
std::string run_result_shape_problem(const nlohmann::json& document);

// Why `document` cannot serve as a kept reference (a result.json, or with need_scene false
// also an angles.json of `repose measure`: both with derived and observed), or "".
std::string kept_result_problem(const nlohmann::json& document, bool need_scene);

}  // namespace repose

// result.json, the one record of a run: `repose run` fills a RunResult and writes it with
// run_result_json() (run/run_session.cpp); every reader (figures, the tradeoff figure,
// calibration targets, the cache check, the report) reads it back with read_run_result(). The
// paths into the file live in this pair of functions and nowhere else, and
// run_result_json(read_run_result(j)) == j holds for every file a build of this format wrote
// (tests/test_io_files.cpp), so a renamed key breaks that test, not a figure at run time.
//
// Sections that their owners produce as documents are kept whole: the scene's echo (scene/),
// the preset's and the model's accounts (run/preset_report), the derived constants
// (run/describe) and the angle meter's results (analysis/angle_meter, written at the top
// level). The numbers the readers use are typed fields parsed from them.
#pragma once
#include <cmath>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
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
    // As the renderer counted them; absent where it wrote none (a still view has no video).
    std::optional<std::int64_t> frames, video_frames, width_px, height_px;
};

struct RunResult {
    bool present = false;  // false: no result (a failed or missing run); every number NaN
    int version = 0;       // read: the file's format; written: always kResultVersion
    std::string repose_version, git_revision, scene_hash;
    // Which run wrote it (its directory's manifest and checkpoints name the same id), and the
    // CRC-32 of the rest of the document (result_checksum): "" in results written before
    // 2026-12-25, which carried neither.
    std::string run_id, checksum;
    nlohmann::json scene;                   // the resolved scene's echo
    nlohmann::json preset, model, derived;  // the owners' documents (see above); null when absent
    // The angle meter's results (theta_*_deg, fit, theta_profile, regime, warnings, ...), the
    // top-level keys of the file other than this struct's own; null without analysis.
    nlohmann::json analysis;

    // Typed numbers, parsed from the sections above by read_run_result(); run_result_json()
    // writes the sections, not these.
    double drum_radius_m = NAN;
    std::optional<std::int64_t> particles;  // derived.particles
    double stiffness_n_m = NAN, dt_over_contact_time = NAN, slice_width_m = NAN;
    ResultEstimate theta_endcap_deg, theta_middle_deg;
    ResultEstimate wall_speed_ratio;  // wall_slip.speed_ratio; NaN from a build before it was measured
    ResultFit fit;
    std::optional<std::string> regime;  // absent: no angle, or no analysis (null in the file)
    std::vector<std::string> warnings;
    bool has_profile = false;
    struct ProfilePoint {
        double z_m, theta_deg, err_deg;
    };
    std::vector<ProfilePoint> profile_raw;

    // What the engine saw ("observed"), written and read as typed fields.
    double max_overlap_pair_fraction = NAN, max_overlap_wall_fraction = NAN;
    double simulated_s = NAN;  // NaN: absent (null in the file)
    std::optional<std::int64_t> steps;

    // The files the run wrote beside result.json ("outputs"); an empty name: not written.
    struct Outputs {
        std::int64_t snapshots = 0;  // how many
        std::string snapshot_index, settled_bed, theta_profile_csv;
        std::string drum_geometry;  // drum.vtp beside the snapshots, for ParaView; absent before 2026-12-25
        bool has_renders = false;   // the run had a renderer (its list may still be empty)
        std::vector<std::string> windows;
        // CRC-32 (8 hex digits) of each file above that readers take numbers from
        // (theta_profile.csv, windows/*.json), by its path; empty before 2026-12-25.
        std::map<std::string, std::string> checksums;
    } outputs;
    std::vector<ResultRender> renders;  // outputs.renders

    // What the run cost on its machine ("cost"): not physics, but the report's cost table
    // quotes it. Everything that depends on the machine's speed, or on how the run was split
    // into sessions, lives here.
    struct Cost {
        // By phase ("settle", "transient", "measure"); absent: null in the file.
        std::optional<std::map<std::string, double>> wall_seconds;
        std::optional<std::map<std::string, std::int64_t>> steps;
        // The process's CPU seconds per phase (NaN, null in the file, for a phase resumed from an
        // older checkpoint); absent in results written before it existed.
        std::optional<std::map<std::string, double>> cpu_seconds;
        double particle_steps_per_second = NAN;
        std::optional<std::int64_t> neighbour_rebuilds;
        bool resumed = false;
        int threads = 1;
        std::string force_kernel, omp_wait_policy;
        struct Rendering {
            double render_seconds = NAN, engine_wait_seconds = NAN;
        };
        std::optional<Rendering> rendering;          // absent: the run had no renderer (null in the file)
        std::vector<std::string> amended_on_resume;  // what resumes changed, in words; empty: not written
        struct ThreadsChange {
            int threads = 1;
            std::int64_t from_step = 0;
        };
        std::vector<ThreadsChange> threads_history;  // empty (not written) unless the thread count changed
    } cost;

    // How long the rotating phases ran and why each ended ("run_length"): fixed lengths, or
    // the accuracy rules (analysis/run_length.hpp) between a floor and a ceiling. Absent in
    // results written before 2026-12-25.
    struct RunLength {
        std::string mode;                                            // "fixed" or "accuracy"
        double target_error_deg = NAN, target_error_zeta_rel = NAN;  // accuracy only (NaN: none)
        double target_error_endcap_deg = NAN;                        // NaN: the angles' target
        struct Phase {
            std::string name, ended, why;  // ended: "length", "stationary", "target" or "ceiling"
            double rev = NAN, floor_rev = NAN, ceiling_rev = NAN;
        };
        std::vector<Phase> phases;
    };
    std::optional<RunLength> run_length;

    // A window of a kept run's snapshots (`repose measure`'s angles.json, the same keys as a
    // result.json plus these): which revolutions it averaged and its slice width.
    struct Window {
        bool present = false;
        double skip_rev = 0, length_rev = NAN;  // NaN length: to the end
        double slice_width_m = NAN;
    } window;

    // A quantity the reports compare by name, in the unit they show it in (degrees; zeta in
    // cm): theta_endcap, theta_middle, theta_inf, delta_theta or zeta. NaN for another name.
    ResultEstimate quantity(const std::string& name) const;

    double particles_number() const { return particles ? double(*particles) : NAN; }
    double steps_number() const { return steps ? double(*steps) : NAN; }
    std::string regime_text() const { return regime.value_or(std::string()); }
    // The angle meter's regimes: "flat" and "S-shaped" surfaces have a dynamic angle of repose;
    // "ill-defined" (too few grains across), "centrifugal" (no free surface) and "slipping"
    // (the bed slides against the cylinder wall) do not.
    bool has_dynamic_angle() const {
        const std::string r = regime_text();
        return r != "ill-defined" && r != "centrifugal" && r != "slipping";
    }
};

// A per-phase object of seconds ({"settle": s, ...}), NaN as null; null when absent.
nlohmann::json phase_seconds_json(const std::optional<std::map<std::string, double>>& by_phase);

// result.json's document for `result`: its sections and typed observed, outputs and cost, at
// format kResultVersion.
nlohmann::json run_result_json(const RunResult& result);

// outputs.renders' list (as the renderer writes it) as typed renders.
std::vector<ResultRender> read_result_renders(const nlohmann::json& list);

// null (a failed run) gives a RunResult with present = false. Throws std::runtime_error for a
// result of a newer format than this build reads.
RunResult read_run_result(const nlohmann::json& document);

// Why `document` is not a result.json `repose run` writes (its required keys and their types),
// or "" when it is.
std::string run_result_shape_problem(const nlohmann::json& document);

// The CRC-32 of `document` without its "checksum" key, as 8 hex digits: what run_result_json's
// writer stores as "checksum", so that an edit after the run shows.
std::string result_checksum(const nlohmann::json& document);
// Why `document`'s checksum does not match it, or "" (also when it carries none: see
// RunResult::checksum). `dir`: its run directory, to check the files outputs.checksums name
// ("" to skip them).
std::string result_checksum_problem(const nlohmann::json& document, const std::string& dir);
// Why the numbers a reader takes from `document` cannot be a run's (an angle that is not a
// finite number of degrees in [0, 90], an error that is negative, a key of the angle meter
// missing or of the wrong type), or "".
std::string result_values_problem(const nlohmann::json& document);

// Why `document` cannot serve as a kept reference (a result.json, or with need_scene false
// also an angles.json of `repose measure`: both with derived and observed), or "".
std::string kept_result_problem(const nlohmann::json& document, bool need_scene);

}  // namespace repose

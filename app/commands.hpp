// The subcommands of `repose`; each returns the process exit code.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "analysis/measure_window.hpp"
#include "bench/bench_session.hpp"
#include "calibration/calibration_session.hpp"
#include "report/figure_set_session.hpp"
#include "run/render_saved_run.hpp"

namespace repose {

struct RunOptions {
    std::string scene_path;
    std::string out_dir;
    bool quiet = false;
    bool force = false;
    bool wait = false;                     // another process writes the directory: wait instead of refusing
    std::vector<std::string> overrides;    // "key.path=JSON value", applied before checking
    std::string resume_dir;                // continue the run in this directory from its checkpoint
    double measure_rev = 0;                // with resume_dir, > 0: end the measurement after this many revolutions
    long checkpoint_every_steps = 0;       // 0: off
    double checkpoint_every_minutes = 10;  // wall-clock; 0: off
    double progress_every_minutes = 10;    // without a terminal: a progress line this often
    int threads = 1;
    bool unlimited = false;  // run past the size limits (grains, steps, snapshots; engine/run_estimate.hpp)
};
int run_command(const RunOptions& options);

struct BenchOptions : BenchSettings {
    bool json = false;
};
int bench_command(const BenchOptions& options);

struct PresetsOptions {
    bool json = false;
};
int presets_command(const PresetsOptions& options);

struct MeasureOptions {
    std::string path;                              // a run directory or one snapshot .vtp
    std::string out_dir;                           // empty: JSON on stdout
    double slice_width_m = 0, chord_fraction = 0;  // 0: from the run's scene, or derived
    RevolutionWindow window;                       // which snapshots (default: all)
};
int measure_command(const MeasureOptions& options);

struct ImportOptions {
    std::string path;        // a LAMMPS/LIGGGHTS text dump or data file
    std::string scene_path;  // the scene whose drum the bed is for
    std::string out_path;    // the bed, .vtp
    std::string axis = "z";
    std::vector<double> origin{0, 0, 0};
    std::string units = "si";
    bool quiet = false;
};
int import_command(const ImportOptions& options);

struct ExportOptions {
    std::string path;      // a bed or snapshot .vtp
    std::string out_path;  // the LAMMPS data file
    double density_kg_m3 = 0;
    bool quiet = false;
};
int export_command(const ExportOptions& options);

struct FitOptions {
    std::string csv_path;
    double length_m = 0;
    double theta_inf_deg = NAN, theta_inf_err_deg = 0;  // given: Theta_inf fixed there (the anchored fit)
};
int fit_command(const FitOptions& options);

struct TheoryOptions {
    double omega_rpm = 20, radius_m = 0.035;
    double c_s_m2 = 111.0, mu = 0.51;
    bool profile = false;
};
int theory_command(const TheoryOptions& options);

using RenderOptions = SavedRunRender;
int render_command(const RenderOptions& options);
int video_command(const RenderOptions& options);

struct RenderBenchOptions : RenderBenchSettings {
    bool json = false;
};
int render_bench_command(const RenderBenchOptions& options);

struct FiguresOptions : FigureSetSessionOptions {
    std::vector<std::string> paths;  // one figure set, or several sharing one cache (each to OUT/<its name>)
};
// argc/argv: for MPI_Init when a launcher (mpirun, srun) started the process.
int figures_command(const FiguresOptions& options, int* argc, char*** argv);

using CalibrateOptions = CalibrationFileOptions;
int calibrate_command(const CalibrateOptions& options, int* argc, char*** argv);

struct CheckOptions {
    std::string path;                    // a scene, figure set or calibration file
    std::vector<std::string> overrides;  // "key.path=JSON value", as run and figures take them
    std::string cache_dir;               // a figure set's or calibration's cache, counted in the estimate
};
int check_command(const CheckOptions& options, int* argc, char*** argv);

}  // namespace repose

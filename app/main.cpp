// repose: rotating-drum DEM, from a JSON scene to snapshots and results.
#include <CLI/CLI.hpp>
#include <vtkLogger.h>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include <unistd.h>

#include "app/cli_checks.hpp"
#include "commands.hpp"
#include "version.hpp"

namespace {

// With --threads above 1, OpenMP's threads wait for each other at every barrier of the step
// loop. A thread that spins without bound keeps its partner from running where another
// process holds a core; one that sleeps at once pays a futex wake at every barrier on a quiet
// machine. So the threads spin briefly, then sleep: OMP_WAIT_POLICY=passive with
// GOMP_SPINCOUNT=2000, about 20 us (the measurements behind it: docs/performance.md, "Two
// threads: the wait at the barriers"). libgomp reads both variables when it loads, before
// main, so they are set by running this program again with them. OMP_WAIT_POLICY set by the
// user (to any value) is kept, and so is GOMP_SPINCOUNT.
void wait_briefly_with_threads(int argc, char** argv) {
    if (std::getenv("OMP_WAIT_POLICY")) return;
    bool threads = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const std::string value = a == "--threads" && i + 1 < argc ? argv[i + 1]
                                  : a.rfind("--threads=", 0) == 0  ? a.substr(10)
                                                                   : "";
        threads = threads || std::atoi(value.c_str()) > 1;
    }
    if (!threads) return;
    ::setenv("OMP_WAIT_POLICY", "passive", 1);
    ::setenv("GOMP_SPINCOUNT", "2000", 0);  // with passive, libgomp takes an explicit count as it is
    ::execv("/proc/self/exe", argv);        // returns only on failure: then run as we are
}

}  // namespace

int main(int argc, char** argv) {
    // A results revision as values.json and calibration.json give it.
    const auto results_revision_check = [](const std::string& s) {
        return s.size() == 16 && s.find_first_not_of("0123456789abcdef") == std::string::npos
                   ? std::string()
                   : "expected 16 lower-case hex digits, e.g. " + std::string(REPOSE_RESULTS_REVISION);
    };
    wait_briefly_with_threads(argc, argv);
    CLI::App app{
        "repose: granular flow in rotating drums (DEM), headless.\n"
        "Reproduces Dury, Ristow, Moss & Nakagawa, Boundary effects on the angle of repose."};
    app.set_version_flag("--version", std::string(REPOSE_VERSION " (" REPOSE_GIT_REVISION ")"));
    app.require_subcommand(1);

    repose::RunOptions run;
    auto* run_cmd = app.add_subcommand("run", "Fill, settle and spin a drum scene; write snapshots and result.json");
    auto* scene_opt = run_cmd->add_option("scene", run.scene_path, "Scene JSON file")->check(CLI::ExistingFile);
    auto* out_opt = run_cmd->add_option("--out", run.out_dir, "Output directory");
    auto* resume_opt =
        run_cmd
            ->add_option("--resume", run.resume_dir,
                         "Continue the interrupted run in this directory from its checkpoint (no scene needed)")
            ->check(CLI::ExistingDirectory);
    resume_opt->excludes(scene_opt)->excludes(out_opt);
    run_cmd
        ->add_option(
            "--measure-rev", run.measure_rev,
            "With --resume: end the measurement after this many revolutions, shorter or longer than the scene's "
            "phases.measure_rev (the run goes on along the same trajectory; windows that would reach past the new "
            "end end with it, and result.json's cost.amended_on_resume says what changed)")
        ->check(CLI::PositiveNumber)
        ->needs(resume_opt);
    run_cmd
        ->add_option("--checkpoint-every-steps", run.checkpoint_every_steps,
                     "Write a checkpoint every N steps (default off)")
        ->check(CLI::NonNegativeNumber);
    run_cmd
        ->add_option("--progress-every-minutes", run.progress_every_minutes,
                     "Without a terminal (a log, a batch job), print a progress line this often (default 10)")
        ->check(CLI::PositiveNumber);
    run_cmd
        ->add_option("--checkpoint-every-minutes", run.checkpoint_every_minutes,
                     "Write a checkpoint every M minutes of wall time (default 10; 0 = off)")
        ->check(CLI::NonNegativeNumber);
    run_cmd->add_flag("--quiet,-q", run.quiet, "No progress line and no summary on stderr");
    run_cmd->add_option("--set", run.overrides,
                        "Override a scene value before it is checked, e.g. --set phases.measure_rev=0.1 "
                        "(the value is JSON; repeatable)");
    run_cmd
        ->add_option("--threads", run.threads,
                     "Threads for the step loop (OpenMP; results are bit-identical for a given count)")
        ->check(CLI::Range(1, 256));
    run_cmd->add_flag("--force", run.force, "Overwrite a directory that holds another scene's results");
    run_cmd->add_flag("--wait", run.wait,
                      "When another repose process writes the directory, wait for it to finish (else refused, exit 2)");
    run_cmd->add_flag(
        "--unlimited", run.unlimited,
        "Run past the size limits (2e7 grains, 1e10 steps, 1e5 snapshots, 100 GB of snapshots): a run that "
        "large is refused by default as a likely mistake");

    repose::BenchOptions bench;
    auto* bench_cmd =
        app.add_subcommand("bench", "Time the rotating phase of fixed drum scenes (2.5 mm grains, R = 3.5 cm)");
    bench_cmd
        ->add_option("--grains", bench.grains,
                     "Grain counts, comma-separated (the drum length follows); default: 3,500 and 29,000; the cost per "
                     "particle-step of each is printed as a ratio to the first's")
        ->delimiter(',')
        ->check(CLI::Range(1000L, 100000000L));
    bench_cmd
        ->add_option("--particle-steps", bench.particle_steps,
                     "Time each size for this many particle-steps (its steps = this / its grains) instead of --steps")
        ->check(CLI::Range(1e4, 1e13));
    bench_cmd->add_option("--threads", bench.threads, "Threads")->check(CLI::Range(1, 1024));
    bench_cmd->add_option("--steps", bench.steps, "Timed steps")->check(CLI::Range(1L, 100000000L));
    bench_cmd->add_flag("--json", bench.json, "Print one JSON object per scene");
    bench_cmd->add_flag(
        "--unsettled", bench.unsettled,
        "Skip settling: step the freshly filled lattice (memory at scale; its speed is not a flowing bed's)");
    bench_cmd
        ->add_flag(
            "--tiled-bed", bench.tiled,
            "Build the bed from copies of one settled periodic slab (2.5 cm, settled once and cached) laid along "
            "the axis: a settled bed of any size in seconds, the same packing at every size")
        ->excludes("--unsettled");
    bench_cmd->add_option(
        "--export-lammps", bench.export_lammps,
        "Also write the settled bed (bed.data) and the same contact constants (params.lmp) for LAMMPS into DIR");
    bench_cmd->add_option("--cache", bench.cache_dir, "Directory for settled benchmark beds (default ~/.cache/repose)");
    bench_cmd
        ->add_option(
            "--warm-steps", bench.warm_steps,
            "Untimed steps of the turning drum before the timed ones (default 0: a bed at rest that starts to turn)")
        ->check(CLI::Range(0L, 100000000L));
    bench_cmd
        ->add_option(
            "--mirrored-copies", bench.mirrored_copies,
            "Step 1, 2 or 4 copies of each bed in turn, mirrored in x and/or z: the same work and memory per grain "
            "in a different order of contact outcomes (a diagnostic: a small bed's cost with and without the branch "
            "predictor learning its contacts)")
        ->check(CLI::IsMember({1, 2, 4}));
    bench_cmd->add_flag(
        "--evict-caches", bench.evict_caches,
        "Flush the engine's arrays from every cache level before each timed step, and time the steps alone (a "
        "diagnostic: a bed's cost when its state streams from memory)");

    repose::MeasureOptions measure;
    repose::PresetsOptions presets;
    auto* presets_cmd = app.add_subcommand(
        "presets",
        "List the presets a scene can pick (\"preset\": NAME), their settings and their measured error and cost");
    presets_cmd->add_flag("--json", presets.json, "Print JSON");

    repose::CheckOptions check;
    auto* check_cmd = app.add_subcommand(
        "check",
        "Check a scene, figure set or calibration file as its command would, print the derived constants "
        "and the estimated cost, and run nothing (exit 2 naming what is wrong)");
    check_cmd->add_option("file", check.path, "Scene, figure-set or calibration JSON")->required();
    check_cmd->add_option("--set", check.overrides, "KEY=JSON override, as run and figures take them");
    check_cmd->add_option("--cache", check.cache_dir,
                          "A figure set's or calibration's run cache, to count what it holds");

    repose::ImportOptions import_bed;
    auto* import_cmd = app.add_subcommand(
        "import",
        "Turn a LAMMPS or LIGGGHTS text dump (its last frame) or atom_style sphere data file into a bed "
        "(.vtp) that a scene starts from with fill.from_bed");
    import_cmd->add_option("path", import_bed.path, "The dump or data file")->required()->check(CLI::ExistingFile);
    import_cmd->add_option("--scene", import_bed.scene_path, "The scene whose drum the bed fills")
        ->required()
        ->check(CLI::ExistingFile);
    import_cmd->add_option("--out", import_bed.out_path, "The bed, .vtp")->required();
    import_cmd->add_option("--axis", import_bed.axis, "The file's axis that is the drum's: x, y or z (default z)");
    import_cmd
        ->add_option("--origin", import_bed.origin,
                     "The point on the drum's axis at its first end cap, in the file's units (default 0 0 0)")
        ->expected(3)
        ->delimiter(',');
    import_cmd->add_option("--units", import_bed.units, "The file's LAMMPS units: si (m) or cgs (cm); default si");
    import_cmd->add_flag("--quiet,-q", import_bed.quiet, "No summary line");

    repose::ExportOptions export_bed;
    auto* export_cmd = app.add_subcommand(
        "export", "Write a bed or snapshot (.vtp) as a LAMMPS atom_style sphere data file (units si)");
    export_cmd->add_option("path", export_bed.path, "The bed or snapshot .vtp")->required()->check(CLI::ExistingFile);
    export_cmd->add_option("--out", export_bed.out_path, "The data file")->required();
    export_cmd
        ->add_option("--density", export_bed.density_kg_m3, "Grain density in kg/m^3 (a snapshot does not carry it)")
        ->required();
    export_cmd->add_flag("--quiet,-q", export_bed.quiet, "No summary line");

    auto* measure_cmd = app.add_subcommand(
        "measure", "Measure Theta(z), end-cap and middle angles, the profile fit and the regime from saved snapshots");
    measure_cmd->add_option("path", measure.path, "Run directory (its snapshots/) or one snapshot .vtp")->required();
    measure_cmd->add_option("--out", measure.out_dir,
                            "Write angles.json and theta_profile.csv here (default: JSON on stdout)");
    measure_cmd->add_option("--slice-width-m", measure.slice_width_m, "Axial slice width (default: the run's, or 2 d)")
        ->check(CLI::PositiveNumber);
    measure_cmd
        ->add_option("--chord-fraction", measure.chord_fraction,
                     "Central fraction of the surface chord for the line fit")
        ->check(CLI::Range(0.1, 1.0));
    measure_cmd
        ->add_option("--skip-rev", measure.window.skip_rev,
                     "Leave out the first REV revolutions of snapshots (stands for a longer transient)")
        ->check(CLI::NonNegativeNumber);
    measure_cmd
        ->add_option("--window-rev", measure.window.length_rev,
                     "Average over REV revolutions of snapshots from there (what a run measuring that long sees; "
                     "default: to the last)")
        ->check(CLI::PositiveNumber);

    repose::FitOptions fit;
    auto* fit_cmd = app.add_subcommand(
        "fit",
        "Fit Theta(z) = Theta_inf + dTheta (exp(-z/zeta) + exp(-(L-z)/zeta)) to a CSV (z_m, theta_deg, err_deg)");
    fit_cmd->add_option("csv", fit.csv_path, "Profile CSV with a header naming z_m, theta_deg, err_deg")
        ->required()
        ->check(CLI::ExistingFile);
    fit_cmd->add_option("--length-m", fit.length_m, "Drum length L (m)")->required()->check(CLI::PositiveNumber);
    fit_cmd->add_option("--theta-inf-deg", fit.theta_inf_deg,
                        "Fix Theta_inf there (say a periodic slab's middle angle) and fit dTheta and zeta only: "
                        "for a profile too short to show its plateau");
    fit_cmd
        ->add_option("--theta-inf-err-deg", fit.theta_inf_err_deg,
                     "The fixed Theta_inf's error, added to zeta's in quadrature (default 0)")
        ->check(CLI::NonNegativeNumber)
        ->needs("--theta-inf-deg");

    repose::TheoryOptions theory;
    auto* theory_cmd = app.add_subcommand("theory", "Theory curves");
    auto* zik_cmd = theory_cmd->add_subcommand(
        "zik", "Zik et al.: Theta at the drum centre (degrees), or the surface with --profile");
    theory_cmd->require_subcommand(1);
    zik_cmd->add_option("--omega-rpm", theory.omega_rpm, "Rotation speed (rpm)")->required();
    zik_cmd->add_option("--radius-m", theory.radius_m, "Drum radius (m)")->required()->check(CLI::PositiveNumber);
    zik_cmd->add_option("--c", theory.c_s_m2, "c in s/m^2 (default 111 = the paper's 0.0111 s/cm^2)")
        ->check(CLI::NonNegativeNumber);
    zik_cmd->add_option("--mu", theory.mu, "tan(Theta0) (default 0.51)")->check(CLI::PositiveNumber);
    zik_cmd->add_flag("--profile", theory.profile, "Print the surface y(x) as CSV instead");

    repose::RenderOptions render;
    auto* render_cmd = app.add_subcommand(
        "render", "Draw one view of a run (its last snapshot) or of one snapshot file as a PNG, off screen");
    render_cmd->add_option("path", render.path, "Run directory or snapshot .vtp")->required();
    render_cmd->add_option("--view", render.view, "endcap, middle, 3d or profile")->required();
    render_cmd->add_option("--size", render.size, "WIDTHxHEIGHT in pixels (default 1280x720)");
    render_cmd->add_option("--out", render.out_path, "Output .png")->required();
    render_cmd
        ->add_option("--index", render.index,
                     "Which snapshot of a run (0-based; default the last; profile: the whole window)")
        ->check(CLI::Range(0L, 1000000000L));
    render_cmd->add_flag("--no-caption", render.no_caption, "Leave out the caption (scene, time, Omega)");
    render_cmd->add_flag("--quiet,-q", render.quiet, "No summary line");

    repose::RenderOptions video;
    auto* video_cmd =
        app.add_subcommand("video", "Render every snapshot of a run and encode an H.264 MP4 (through ffmpeg)");
    video_cmd->add_option("path", video.path, "Run directory")->required();
    video_cmd->add_option("--view", video.view, "endcap, middle, 3d or profile")->required();
    video_cmd->add_option("--fps", video.fps, "Frames per second in [0.1, 240] (default 10), as a scene's renders take")
        ->check(CLI::Range(0.1, 240.0));
    video_cmd->add_option("--size", video.size, "WIDTHxHEIGHT in pixels, both even (default 1280x720)");
    video_cmd->add_option("--out", video.out_path, "Output .mp4")->required();
    video_cmd->add_flag("--no-caption", video.no_caption, "Leave out the caption");
    video_cmd->add_flag("--quiet,-q", video.quiet, "No progress line and no summary");

    repose::RenderBenchOptions render_bench;
    auto* render_bench_cmd = app.add_subcommand("bench-render", "Time each view and the video path on a synthetic bed");
    render_bench_cmd->add_option("--grains", render_bench.grains, "Grains in the bed (default 30,000)")
        ->check(CLI::Range(100L, 10000000L));
    render_bench_cmd->add_option("--size", render_bench.size, "WIDTHxHEIGHT (default 1280x720)");
    render_bench_cmd->add_option("--frames", render_bench.frames, "Frames per view (default 10)")
        ->check(CLI::Range(2, 10000));
    render_bench_cmd->add_flag("--json", render_bench.json, "Print one JSON object");

    repose::FiguresOptions figures;
    auto* figures_cmd = app.add_subcommand(
        "figures",
        "Run a figure set (sweeps of scenes, cached by scene hash, in parallel; under mpirun over the ranks) "
        "and draw its figures and report");
    figures_cmd
        ->add_option("figure_set", figures.paths,
                     "Figure-set JSON (see configs/figures/); several run one after another, each to OUT/<its name>, "
                     "sharing one cache, and the dry run adds up their cost with shared runs counted once")
        ->required()
        ->check(CLI::ExistingFile);
    figures_cmd
        ->add_option("--out", figures.out_dir,
                     "Output directory: report.html, report.md, values.json, figures/ (with several sets, one "
                     "directory per set in it)")
        ->required();
    figures_cmd->add_option("--cache", figures.cache_dir, "Run cache, shared between figure sets (default OUT/cache)");
    figures_cmd
        ->add_option("--jobs,-j", figures.jobs, "Runs at once (per MPI rank); default: the CPUs this process may use")
        ->check(CLI::Range(1, 4096));
    figures_cmd
        ->add_option("--checkpoint-every-minutes", figures.checkpoint_every_minutes,
                     "Checkpoint each run every M minutes of wall time (default 2; 0 = only when stopped)")
        ->check(CLI::NonNegativeNumber);
    figures_cmd
        ->add_option("--progress-every-minutes", figures.progress_every_minutes,
                     "Print the running runs' progress and the session's ETA every M minutes (default 1; 0 = off)")
        ->check(CLI::NonNegativeNumber);
    figures_cmd->add_flag("--retry-failed", figures.retry_failed,
                          "Run again the points that failed in an earlier session");
    figures_cmd
        ->add_option("--png-dpi", figures.png_dpi,
                     "The PNG figures' resolution: the set's chart size (default 960 x 640 px) is 6.4 x 4.27 in at "
                     "150 dpi; 300 doubles its pixels and its text size, for print (the SVG and PDF are vectors)")
        ->check(CLI::Range(50.0, 1200.0));
    auto* dry_run_flag = figures_cmd->add_flag(
        "--dry-run", figures.dry_run, "Check the set and print its points and what the cache holds; run nothing");
    figures_cmd
        ->add_flag("--so-far", figures.so_far,
                   "Draw the report from the runs finished so far, while a long set is still running or between "
                   "its sessions: runs nothing, into OUT/so_far (OUT/<set>/so_far with several sets), the "
                   "points not finished listed with how far each is and left out of the figures and fits (a set "
                   "whose runs are all done gets its complete report); the complete report replaces it")
        ->excludes(dry_run_flag);
    figures_cmd->add_flag("--quiet,-q", figures.quiet, "Only errors and the report's path");
    figures_cmd
        ->add_option(
            "--results-revision", figures.results_revision,
            "Draw the report from the cache's runs made by a build of this results revision (16 hex digits, as "
            "values.json gives it) instead of this build's own: runs nothing, so every run must be in the cache")
        ->check(results_revision_check);
    figures_cmd
        ->add_option("--adopt-revision", figures.adopt_revision,
                     "Continue a cache made by a build of this results revision (16 hex digits): this build first "
                     "re-runs one cached point (the cheapest, or compares again the one it re-ran before) and goes "
                     "on, keying its runs under that revision, only if the result is identical bit for bit")
        ->check(results_revision_check)
        ->excludes("--results-revision");
    figures_cmd->add_option(
        "--set", figures.overrides,
        "Override a scene value of every point, e.g. --set phases.measure_rev=0.5 (JSON value; repeatable; "
        "a sweep's own values win)");

    repose::CalibrateOptions calibrate;
    auto* calibrate_cmd = app.add_subcommand(
        "calibrate",
        "Fit a material's free contact parameters to measured targets (angles of repose at several speeds, ...) "
        "through cached drum runs; report the values with intervals, correlations and what the targets leave open "
        "(docs/calibration.md)");
    calibrate_cmd->add_option("calibration", calibrate.path, "Calibration JSON (see configs/calibration/)")
        ->required()
        ->check(CLI::ExistingFile);
    calibrate_cmd
        ->add_option("--out", calibrate.out_dir,
                     "Output directory: calibration.json, calibrated_scene.json, report.html, report.md, figures/")
        ->required();
    calibrate_cmd->add_option("--cache", calibrate.cache_dir, "Run cache, shared with figure sets (default OUT/cache)");
    calibrate_cmd
        ->add_option("--jobs,-j", calibrate.jobs, "Runs at once (per MPI rank); default: the CPUs this process may use")
        ->check(CLI::Range(1, 4096));
    calibrate_cmd
        ->add_option("--checkpoint-every-minutes", calibrate.checkpoint_every_minutes,
                     "Checkpoint each run every M minutes of wall time (default 2; 0 = only when stopped)")
        ->check(CLI::NonNegativeNumber);
    calibrate_cmd
        ->add_option("--progress-every-minutes", calibrate.progress_every_minutes,
                     "Print the running runs' progress and the session's ETA every M minutes (default 1; 0 = off)")
        ->check(CLI::NonNegativeNumber);
    calibrate_cmd->add_flag("--retry-failed", calibrate.retry_failed,
                            "Run again the runs that failed in an earlier session");
    calibrate_cmd->add_flag(
        "--dry-run", calibrate.dry_run,
        "Check the file, replay what the cache holds, print the next runs and the cost estimate; run nothing");
    calibrate_cmd->add_flag("--quiet,-q", calibrate.quiet, "Only errors and the report's path");
    calibrate_cmd
        ->add_option("--adopt-revision", calibrate.adopt_revision,
                     "Continue a cache made by a build of this results revision (16 hex digits): its runs are reused "
                     "and this build's new runs are keyed under it. Only for a build whose results are known to be "
                     "the same (re-run one cached point and compare: docs/calibration.md); the report names both")
        ->check(results_revision_check);

    // Where each command's full story is (the docs ship with the source and the install).
    const std::pair<CLI::App*, const char*> docs[] = {
        {run_cmd, "docs/scenes.md (every key), docs/long-runs.md (checkpoints, --resume, limits)"},
        {bench_cmd, "docs/performance.md"},
        {presets_cmd, "docs/presets-and-accuracy.md"},
        {measure_cmd, "docs/measuring.md"},
        {fit_cmd, "docs/measuring.md"},
        {theory_cmd, "docs/model.md"},
        {render_cmd, "docs/images-and-videos.md"},
        {video_cmd, "docs/images-and-videos.md"},
        {render_bench_cmd, "docs/performance.md"},
        {figures_cmd, "docs/figure-sets.md"},
        {calibrate_cmd, "docs/calibration.md"},
        {check_cmd, "docs/scenes.md, docs/figure-sets.md, docs/calibration.md"},
        {import_cmd, "docs/interop.md"},
        {export_cmd, "docs/interop.md"}};
    for (const auto& [cmd, file] : docs) cmd->footer(std::string("\nMore: ") + file);
    app.footer("\nMore: README.md (everyday use), docs/ (one file per subject), `repose COMMAND --help`");

    // A missing or unknown command, or an option the command does not have, is named as such
    // (CLI11 would say a subcommand is required, or report the next word as a missing file).
    if (const std::string why = repose::cli_usage_problem(app, argc, argv); !why.empty()) {
        std::fprintf(stderr, "repose: %s\n", why.c_str());
        return 2;
    }

    // VTK's own log lines would duplicate (in colour) the errors the commands report.
    // REPOSE_VTK_LOG=1 keeps them, for debugging.
    if (!std::getenv("REPOSE_VTK_LOG")) vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // CLI11 prints the message; every usage error (a missing file, a bad option) exits 2,
        // as the docs promise, and --help 0.
        const int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }
    try {
        if (*run_cmd) {
            if (run.resume_dir.empty() && (run.scene_path.empty() || run.out_dir.empty())) {
                std::fprintf(stderr, "repose run: give a scene and --out DIR, or --resume DIR\n");
                return 2;
            }
            return repose::run_command(run);
        }
        if (*bench_cmd) return repose::bench_command(bench);
        if (*presets_cmd) return repose::presets_command(presets);
        if (*measure_cmd) return repose::measure_command(measure);
        if (*fit_cmd) return repose::fit_command(fit);
        if (*theory_cmd) return repose::theory_command(theory);
        if (*render_cmd) return repose::render_command(render);
        if (*video_cmd) return repose::video_command(video);
        if (*figures_cmd) return repose::figures_command(figures, &argc, &argv);
        if (*calibrate_cmd) return repose::calibrate_command(calibrate, &argc, &argv);
        if (*render_bench_cmd) return repose::render_bench_command(render_bench);
        if (*check_cmd) return repose::check_command(check, &argc, &argv);
        if (*import_cmd) return repose::import_command(import_bed);
        if (*export_cmd) return repose::export_command(export_bed);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "repose: error: %s\n", e.what());
        return 1;
    }
    return 0;
}

// `repose calibrate`: a calibration file to calibrated parameters. Argument handling and
// output placement only; the search is calibration/response_surface_search, the runs go
// through calibration/calibration_session (the figure-set machinery), the outputs through
// calibration/calibration_report.
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "calibration/calibration_report.hpp"
#include "calibration/calibration_session.hpp"
#include "calibration/calibration_spec.hpp"
#include "commands.hpp"
#include "scene/json_reader.hpp"
#include "render/offscreen_canvas.hpp"
#include "report/mpi_world.hpp"
#include "report/plan_runs.hpp"
#include "version.hpp"

namespace fs = std::filesystem;

namespace repose {

int calibrate_command(const CalibrateOptions& o, int* argc, char*** argv) {
    const auto t0 = std::chrono::steady_clock::now();
    MpiWorld world = mpi_start(argc, argv);
    const bool root = world.rank == 0;
    struct Finish {
        MpiWorld& w;
        ~Finish() { mpi_finish(w); }
    } finish{world};
    CalibrationSpec spec;
    try {
        spec = load_calibration(o.path);
    } catch (const ConfigError& e) {
        if (root) std::fprintf(stderr, "repose: calibration error: %s\n", e.what());
        return 2;
    }
    const std::string out = fs::absolute(o.out_dir).lexically_normal().string();
    CalibrationSessionOptions so;
    so.cache_dir = fs::absolute(o.cache_dir.empty() ? out + "/cache" : o.cache_dir).lexically_normal().string();
    so.revision = o.adopt_revision.empty() ? std::string(REPOSE_RESULTS_REVISION) : o.adopt_revision;
    so.dry_run = o.dry_run;
    so.runner.program = fs::read_symlink("/proc/self/exe").string();
    so.runner.jobs = o.jobs > 0 ? o.jobs : default_jobs(world.local_size);
    so.runner.checkpoint_every_minutes = o.checkpoint_every_minutes;
    so.runner.retry_failed = o.retry_failed;
    so.runner.quiet = o.quiet;
    so.runner.command = "repose calibrate";
    so.runner.prefix = world.size > 1 ? "[rank " + std::to_string(world.rank) + "] " : "";

    if (root && !o.quiet) {
        std::fprintf(
            stderr,
            "repose calibrate: %s: %zu free parameter(s), %zu target(s) at %zu condition(s); budget %zu evaluations",
            spec.name.c_str(), spec.parameters.size(), spec.targets.size(), spec.groups.size(),
            spec.search.max_evaluations);
        if (std::isfinite(spec.search.max_core_s))
            std::fprintf(stderr, ", %.3g core-hours", spec.search.max_core_s / 3600);
        std::fprintf(stderr, "; cache %s\n", so.cache_dir.c_str());
        if (so.revision != REPOSE_RESULTS_REVISION)
            std::fprintf(stderr,
                         "repose calibrate: runs keyed under results revision %s (--adopt-revision), made or continued "
                         "by this build of results revision %s\n",
                         so.revision.c_str(), REPOSE_RESULTS_REVISION);
    }
    if (!o.dry_run && root) {
        std::error_code ec;
        fs::create_directories(out, ec);
        if (ec) {
            std::fprintf(stderr, "repose: error: --out %s: cannot create the directory (%s)\n", out.c_str(),
                         ec.message().c_str());
            return 1;
        }
        // An interrupted session must not leave an earlier result that looks complete.
        for (const char* f :
             {"calibration.json", "calibrated_scene.json", "calibrated_material.json", "report.md", "report.html"})
            fs::remove(out + "/" + f, ec);
    }

    ResponseSurfaceSearch search(
        spec.parameters,
        [&] {
            std::vector<Measured> t;
            for (const auto& target : spec.targets) t.push_back(target.measured);
            return t;
        }(),
        spec.search);
    CalibrationOutcome outcome;
    try {
        outcome = run_calibration(spec, search, so, world);
    } catch (const ConfigError& e) {
        // A scene the search proposed that the planner refuses (the bounds were checked; a
        // combination of parameters can still fail, e.g. dt against the stability bound).
        if (root) std::fprintf(stderr, "repose: calibration error: %s: %s\n", o.path.c_str(), e.what());
        return 2;
    }
    if (!root) return 0;
    if (o.dry_run) {
        const std::size_t done = search.history().size();
        if (outcome.dry_run_stopped) {
            // The whole search, bounded by its budget: each evaluation costs about what this batch's do.
            const double per = outcome.estimated_core_s_per_evaluation / 3600;
            char budget_text[96] = "";
            if (std::isfinite(spec.search.max_core_s))
                std::snprintf(budget_text, sizeof budget_text, ", or the budget's %.3g core-hours",
                              spec.search.max_core_s / 3600);
            const std::size_t left = spec.search.max_evaluations > done ? spec.search.max_evaluations - done : 0;
            std::printf(
                "estimate: about %.3g core-hours per evaluation (%zu conditions); this batch %.3g core-hours not in "
                "the cache; "
                "the budget's %zu evaluations (%zu done, a screen of %zu, then a step and its check or a new star of "
                "%zu) at most "
                "about %.3g core-hours more%s\n",
                per, spec.groups.size(), outcome.estimated_core_s_next / 3600, spec.search.max_evaluations, done,
                2 * spec.parameters.size() + 1, 2 * spec.parameters.size(), per * double(left), budget_text);
        } else {
            std::printf(
                "the search has ended (%s: %s) after %zu evaluations, all in the cache; the next run writes the "
                "report\n",
                search_state_name(search.state()), search.reason().c_str(), done);
        }
        return 0;
    }
    if (outcome.signal || outcome.unfinished) {
        std::fprintf(
            stderr,
            "repose calibrate: stopped%s after %zu finished evaluations with %zu runs unfinished (their checkpoints "
            "are in %s); "
            "no report written.\nrepose calibrate: continue with the same command; finished runs are not run again\n",
            outcome.signal ? (outcome.signal == 15 ? " by SIGTERM" : " by SIGINT") : "", search.history().size(),
            outcome.unfinished, so.cache_dir.c_str());
        return outcome.signal ? 128 + outcome.signal : 1;
    }
    CalibrationReportInput in;
    in.spec = &spec;
    in.search = &search;
    in.outcome = &outcome;
    in.results_revision = so.revision;
    in.cache_dir = so.cache_dir;
    in.session_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    nlohmann::json written;
    try {
        written = write_calibration_report(in, out);
    } catch (const RenderError& e) {
        std::fprintf(stderr, "repose: error: drawing the calibration's figures: %s\n", e.what());
        return 1;
    }
    const auto& fit = search.fit();
    if (search.has_fit()) {
        for (std::size_t j = 0; j < spec.parameters.size(); ++j)
            std::fprintf(
                stderr, "repose calibrate: %s = %.5g %s\n", spec.parameters[j].key.c_str(), fit.theta[j],
                fit.identified[j] ? ("+- " + std::to_string(fit.err[j])).c_str() : "(not identified by these targets)");
        if (fit.dof > 0) std::fprintf(stderr, "repose calibrate: chi2/dof = %.3g / %d\n", fit.chi2, fit.dof);
    }
    std::fprintf(stderr, "repose calibrate: %s (%s); report %s/report.html, scene %s/calibrated_scene.json\n",
                 search_state_name(search.state()), search.reason().c_str(), out.c_str(), out.c_str());
    if (written.contains("verification_warning"))
        std::fprintf(stderr, "repose calibrate: warning: %s\n",
                     written["verification_warning"].get<std::string>().c_str());
    switch (search.state()) {
        case SearchState::converged:
        case SearchState::screened: return 0;
        case SearchState::budget_spent: return 3;
        case SearchState::unverified: return 5;
        default: return 4;
    }
}

}  // namespace repose

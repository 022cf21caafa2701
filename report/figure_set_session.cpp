// A figure set from its file to its report: plan (every point checked before anything
// runs) -> runs (cached by key, in parallel, over MPI ranks) -> figures -> report.
#include "figure_set_session.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <map>
#include <set>

#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "render/offscreen_canvas.hpp"
#include "report/campaign_summary.hpp"
#include "figures/figure_data.hpp"
#include "report/figure_plot.hpp"
#include "figures/figure_set.hpp"
#include "study/plan_runs.hpp"
#include "study/point_plan.hpp"
#include "study/point_runner.hpp"
#include "report/report_writer.hpp"
#include "scene/json_reader.hpp"
#include "scene/scene_json.hpp"
#include "version.hpp"
#include "figures/figure_plan.hpp"

namespace fs = std::filesystem;

namespace repose {

namespace {

RunnerOptions runner_options(const FigureSetSessionOptions& o, const MpiWorld& world) {
    RunnerOptions ro;
    ro.program = o.program.empty() ? fs::read_symlink("/proc/self/exe").string() : o.program;
    ro.jobs = o.jobs > 0 ? o.jobs : default_jobs(world.local_size);
    ro.checkpoint_every_minutes = o.checkpoint_every_minutes;
    ro.progress_every_minutes = o.progress_every_minutes;
    ro.retry_failed = o.retry_failed;
    ro.quiet = o.quiet;
    ro.prefix = world.size > 1 ? "[rank " + std::to_string(world.rank) + "] " : "";
    return ro;
}

// verify_adoption on the root, its verdict on every rank: 0 (adopted: message says how), 1
// (refused, said on stderr) or 128 + N (stopped by signal N).
int adopt_or_refuse(const PlanJobs& pj, const std::string& cache, const std::string& revision,
                    const FigureSetSessionOptions& o, const RunnerOptions& ro, const MpiWorld& world,
                    std::string& message) {
    int verdict = 0;
    if (world.rank == 0) {
        int stop = 0;
        if (!o.quiet)
            std::fprintf(stderr, "repose figures: --adopt-revision %s: checking this build on one cached point\n",
                         revision.c_str());
        const AdoptionCheck check = verify_adoption(pj, cache, revision, REPOSE_RESULTS_REVISION, ro, stop);
        if (stop) {
            verdict = 128 + stop;
        } else if (!check.ok) {
            std::fprintf(stderr, "repose: error: --adopt-revision %s: %s\n", revision.c_str(), check.message.c_str());
            verdict = 1;
        } else {
            if (!o.quiet) std::fprintf(stderr, "repose figures: %s\n", check.message.c_str());
            message = check.message;
        }
    }
    return mpi_broadcast(world, verdict);
}

// The dry run's line for the check a session makes first: the re-run of `job` (of the set
// `set_path` when a campaign has several), or, where this build re-ran it before, the
// comparison of that kept re-run.
void print_adoption_check(const RunJob& job, const std::string& set_path, const std::string& cache,
                          const std::string& revision) {
    const std::string of = set_path.empty() ? std::string() : " of " + set_path;
    const std::string kept = verify_dir(job, cache, revision, REPOSE_RESULTS_REVISION);
    if (fs::exists(kept + "/result.json"))
        std::printf(
            "--adopt-revision %s: a session first compares this build's re-run of %s%s, kept in %s, with the cached "
            "run again, and goes on only if it is identical\n",
            revision.c_str(), job.label.c_str(), of.c_str(), kept.c_str());
    else
        std::printf(
            "--adopt-revision %s: a session first re-runs %s%s (~%.3g particle-steps) with this build (results "
            "revision %s) and goes on only if it is identical\n",
            revision.c_str(), job.label.c_str(), of.c_str(), job.cost_estimate, REPOSE_RESULTS_REVISION);
}

// The figures' numbers, their charts (or copied images) in report_dir/figures; false, with the
// error said, when a chart cannot be drawn.
// A chart's pixels at the asked resolution (the set's size is at 150 dpi; 0 keeps it).
int png_size(int px_at_150_dpi, double dpi) {
    return dpi > 0 ? int(std::lround(px_at_150_dpi * dpi / 150.0)) : px_at_150_dpi;
}

bool draw_figures(const FigureSet& set, const Plan& plan, const std::vector<PointOutcome>& points,
                  const std::string& report_dir, double png_dpi, ReportInput& in) {
    try {
        for (const FigureSpec& f : set.figures) {
            FigureData d = figure_data(f, plan, points);
            for (auto& note : shortcut_notes(f, plan, in.shortcuts)) d.notes.push_back(std::move(note));
            FigureFiles files;
            if (f.kind->copies_images) {
                int n = 0;
                for (const auto& im : d.images) {
                    const std::string name = "figures/" + f.id + "_" + std::to_string(n++) + "_" + im.view + ".png";
                    std::error_code ec;
                    fs::copy_file(im.source, report_dir + "/" + name, fs::copy_options::overwrite_existing, ec);
                    if (ec) {
                        d.notes.push_back("image missing: " + im.source + " (" + ec.message() + ")");
                        continue;
                    }
                    files.images.emplace_back(im.point + ": " + im.view + " view", name);
                }
            } else {
                for (const auto& file :
                     write_figure_files(d, png_size(set.chart_width_px, png_dpi),
                                        png_size(set.chart_height_px, png_dpi), report_dir + "/figures"))
                    files.charts.push_back("figures/" + file);
            }
            in.figures.push_back(std::move(d));
            in.files.push_back(std::move(files));
        }
    } catch (const RenderError& e) {
        std::fprintf(stderr, "repose: error: drawing the figures: %s\n", e.what());
        return false;
    }
    return true;
}

// The dry run of a set: its plan and, adopting another build's runs, the check a session
// makes first.
void print_set_dry_run(const Plan& plan, const PlanJobs& plan_jobs_, const std::vector<std::string>& warnings,
                       bool adopting, bool verified, const std::string& cache, const std::string& revision) {
    print_plan(plan, plan_jobs_, warnings);
    if (adopting && !verified) {
        // What a real session does first: the check verify_adoption makes.
        const RunJob* pick = adoption_point(plan_jobs_, cache, revision, REPOSE_RESULTS_REVISION);
        if (pick)
            print_adoption_check(*pick, "", cache, revision);
        else
            std::printf(
                "--adopt-revision %s: no point of this plan is in the cache under that revision: a "
                "session would refuse (nothing to verify against)\n",
                revision.c_str());
    }
}

// What the session says of its report, and its exit status (4: points failed).
int report_status(const FigureSetSessionOptions& o, const FigureSet& set, const std::vector<PointOutcome>& points,
                  const ReportInput& in, bool so_far, const std::string& report_dir) {
    std::size_t failed = 0, empty = 0, pending = 0;
    for (const auto& p : points) failed += !p.ok && !p.pending, pending += p.pending;
    for (const auto& f : in.figures) empty += f.empty;
    if (!o.quiet && failed)
        std::fprintf(stderr, "repose figures: %zu of %zu points failed (see the report)\n", failed, points.size());
    if (!o.quiet && empty)
        std::fprintf(stderr, "repose figures: %zu figures have no simulated data (see the report)\n", empty);
    if (so_far)
        std::fprintf(stderr, "repose figures: %s: %zu of %zu points not finished yet (not drawn)\n", set.name.c_str(),
                     pending, points.size());
    else if (o.so_far)
        std::fprintf(stderr, "repose figures: %s: every run has finished: its complete report\n", set.name.c_str());
    std::fprintf(stderr, "repose figures: report %s/report.html (also report.md, values.json)\n", report_dir.c_str());
    return failed ? 4 : 0;
}

// The set that holds the campaign's adoption point: one this build checked before (it is
// compared again, not re-run), else the cheapest cached point of all the sets; -1 for none.
int campaign_adoption_set(const std::vector<PlanJobs>& plans, const std::vector<bool>& planned,
                          const std::string& cache, const std::string& revision) {
    int pick = -1;
    for (std::size_t i = 0; i < plans.size() && pick < 0; ++i) {
        const RunJob* job = planned[i] ? adoption_point(plans[i], cache, revision, REPOSE_RESULTS_REVISION) : nullptr;
        if (job && fs::exists(verify_dir(*job, cache, revision, REPOSE_RESULTS_REVISION) + "/result.json"))
            pick = int(i);
    }
    if (pick < 0) {
        const RunJob* cheapest = nullptr;
        for (std::size_t i = 0; i < plans.size(); ++i) {
            const RunJob* job = planned[i] ? cheapest_cached_point(plans[i]) : nullptr;
            if (job && (!cheapest || job->cost_estimate < cheapest->cost_estimate)) pick = int(i), cheapest = job;
        }
    }
    return pick;
}

// Every set's runs as one pool, each once: set by set in the order given (each set's beds,
// then its longest runs first), a core that the set cannot use taking the next set's runs.
PlanJobs campaign_pool(const std::vector<PlanJobs>& plans, const std::vector<bool>& planned) {
    PlanJobs pool;
    std::map<std::string, std::size_t> at;  // cache directory -> index in the pool
    for (std::size_t i = 0; i < plans.size(); ++i)
        for (std::size_t k = 0; planned[i] && k < plans[i].bed_jobs; ++k)
            if (at.emplace(plans[i].jobs[k].dir, pool.jobs.size()).second) {
                pool.jobs.push_back(plans[i].jobs[k]);
                pool.jobs.back().priority = -int(i);
            }
    pool.bed_jobs = pool.jobs.size();
    for (std::size_t i = 0; i < plans.size(); ++i)
        for (std::size_t k = plans[i].bed_jobs; planned[i] && k < plans[i].jobs.size(); ++k) {
            RunJob job = plans[i].jobs[k];
            if (job.depends >= 0) job.depends = int(at.at(plans[i].jobs[std::size_t(job.depends)].dir));
            job.priority = -int(i);
            if (at.emplace(job.dir, pool.jobs.size()).second) pool.jobs.push_back(job);
        }
    return pool;
}

// The dry run's total over the sets, every run once, its measured cost, and the adoption check.
void print_campaign_total(const std::vector<std::string>& paths, const std::vector<PlanJobs>& plans,
                          const std::map<std::string, std::pair<double, bool>>& runs,
                          const std::map<std::string, const RunJob*>& run_jobs_by_dir, bool adopting, int pick,
                          const std::string& cache, const std::string& revision) {
    double total = 0, left = 0;
    for (const auto& [dir, r] : runs) {
        total += r.first;
        if (!r.second) left += r.first;
    }
    std::printf(
        "== all %zu sets together: %zu runs and beds, each counted once: %.3g particle-steps, about %.3g "
        "core-hours at %.0e particle-steps/s per core (%.3g core-hours not in the cache %s)\n",
        paths.size(), runs.size(), total, total / kPlanningParticleStepsPerCoreSecond / 3600,
        kPlanningParticleStepsPerCoreSecond, left / kPlanningParticleStepsPerCoreSecond / 3600, cache.c_str());
    std::vector<const RunJob*> all;
    for (const auto& [dir, job] : run_jobs_by_dir) all.push_back(job);
    const std::string measured = measured_cost_line(measured_cost(all), left);
    if (!measured.empty()) std::printf("== %s\n", measured.c_str());
    if (adopting && pick >= 0) {
        print_adoption_check(*adoption_point(plans[pick], cache, revision, REPOSE_RESULTS_REVISION), paths[pick], cache,
                             revision);
    } else if (adopting) {
        std::printf(
            "--adopt-revision %s: no point of these sets is in the cache under that revision: a session would "
            "refuse (nothing to verify against)\n",
            revision.c_str());
    }
}

// Set i's own session: its report in OUT/<its file's stem>, the campaign's cache, the
// adoption already checked, and the failed runs the pool has retried not retried again.
FigureSetSessionOptions set_session_options(const FigureSetSessionOptions& o, const std::string& path,
                                            const std::string& out, const std::string& cache,
                                            const std::string& adoption) {
    FigureSetSessionOptions one = o;
    one.path = path;
    one.out_dir = out + "/" + fs::path(path).stem().string();
    one.cache_dir = cache;
    one.adoption_verified =
        !o.adopt_revision.empty() ? (o.dry_run ? std::string("(dry run)") : adoption) : std::string();
    if (!o.dry_run) one.retry_failed = false;
    return one;
}

// OUT/campaign.*: what each set's report (complete or so far) says, side by side.
void write_summary(const std::vector<std::string>& paths, const std::string& out, bool quiet) {
    std::vector<CampaignSet> sets;
    for (const auto& path : paths)
        sets.push_back({fs::path(path).stem().string(), out + "/" + fs::path(path).stem().string()});
    try {
        const CampaignCounts counts = write_campaign_summary(sets, out);
        if (!quiet)
            std::fprintf(stderr, "repose figures: campaign summary %s/campaign.html (%zu of %zu sets complete)\n",
                         out.c_str(), counts.complete, counts.sets);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "repose: error: the campaign summary in %s: %s\n", out.c_str(), e.what());
    }
}

// A campaign stopped before its runs were done: the sets whose runs are all done still get
// their reports (from the cache, in seconds), and the summary; its exit status.
int stopped_campaign(const std::vector<std::string>& paths, const std::vector<PlanJobs>& plans,
                     const std::vector<bool>& planned, const PlanOutcomes& ran, bool root, const std::string& out,
                     const std::string& cache, const FigureSetSessionOptions& o, const MpiWorld& world,
                     const std::function<FigureSetSessionOptions(std::size_t)>& set_options) {
    // The sets whose runs are all done still get their reports (from the cache, in
    // seconds): a session stopped at its end keeps what it finished.
    for (std::size_t i = 0; i < paths.size(); ++i)
        if (planned[i] && jobs_missing(plans[i]) == 0) run_figure_set(set_options(i), world);
    if (root) write_summary(paths, out, o.quiet);
    if (root)
        std::fprintf(stderr,
                     "repose figures: stopped%s with %zu runs unfinished (their checkpoints are in %s); no "
                     "report written.\n"
                     "repose figures: continue with the same command; finished runs are not run again "
                     "(--so-far draws each set's report from the runs finished so far)\n",
                     ran.signal ? (ran.signal == 15 ? " by SIGTERM" : " by SIGINT") : "", ran.unfinished,
                     cache.c_str());
    return ran.signal ? 128 + ran.signal : 1;
}

// The root's preparation of a report: warnings said, the report's folder made, and an
// earlier report removed (an interrupted session must not leave one that looks complete);
// false, said, when the folder cannot be made.
bool prepare_report_dir(const FigureSetSessionOptions& o, const FigureSet& set, const Plan& plan,
                        const std::vector<std::string>& warnings, const std::string& report_dir,
                        const std::string& cache) {
    for (const auto& w : warnings) std::fprintf(stderr, "repose figures: warning: %s\n", w.c_str());
    std::error_code ec;
    fs::create_directories(report_dir + "/figures", ec);
    if (ec) {
        std::fprintf(stderr, "repose: error: --out %s: cannot create the directory (%s)\n", report_dir.c_str(),
                     ec.message().c_str());
        return false;
    }
    // An interrupted session must not leave an earlier report that looks complete.
    for (const char* f : {"report.html", "report.md", "values.json", "measured_presets.json"})
        fs::remove(report_dir + "/" + f, ec);
    if (!o.quiet)
        std::fprintf(stderr, "repose figures: %s: %zu points, %zu shared beds; cache %s\n", set.name.c_str(),
                     plan.points.size(), plan.beds.size(), cache.c_str());
    return true;
}

// Another build's runs are drawn, never added to: true when this build would have to make
// some of them (said, by the root).
bool runs_missing_under(const std::string& revision, const PlanJobs& plan_jobs_, const std::string& cache, bool root) {
    // This build's code is not the one that made them: it may draw its runs, never add to them.
    const std::size_t missing = jobs_missing(plan_jobs_);
    if (!missing) return false;
    if (root)
        std::fprintf(stderr,
                     "repose: error: --results-revision %s: %zu of %zu runs are not in the cache %s for that revision, "
                     "and this build (results revision %s) cannot make them; run the set with a build of that "
                     "revision (--dry-run lists them)\n",
                     revision.c_str(), missing, plan_jobs_.jobs.size(), cache.c_str(), REPOSE_RESULTS_REVISION);
    return true;
}

// What the report says of whose runs it draws (--so-far, an adoption verified before), or the
// adoption's verdict on this set: non-zero when refused or stopped.
int revision_warnings(const FigureSetSessionOptions& o, const PlanJobs& plan_jobs_, const std::string& cache,
                      const std::string& revision, const RunnerOptions& ro, const MpiWorld& world,
                      std::vector<std::string>& warnings) {
    const bool adopting = !o.adopt_revision.empty(), verified = !o.adoption_verified.empty();
    if (o.so_far) {
        // Runs nothing and checks nothing: it only reads what the cache holds.
        if (revision != REPOSE_RESULTS_REVISION)
            warnings.push_back("drawn by --so-far from the cache's runs of results revision " + revision +
                               ", which this build (" + REPOSE_RESULTS_REVISION + ") did not check again");
    } else if (adopting && verified) {
        warnings.push_back("runs keyed under results revision " + revision +
                           " (--adopt-revision): " + o.adoption_verified);
    } else if (adopting) {
        // Another build's runs, continued by this one: only once a re-run shows the same bits.
        std::string message;
        const int verdict = adopt_or_refuse(plan_jobs_, cache, revision, o, ro, world, message);
        if (verdict) return verdict;
        warnings.push_back("runs keyed under results revision " + revision + " (--adopt-revision): " + message);
    }
    return 0;
}

}  // namespace

int run_figure_set(const FigureSetSessionOptions& o, const MpiWorld& world) {
    const auto t0 = std::chrono::steady_clock::now();
    const bool root = world.rank == 0;

    // Keys name the build whose code made the results: this one, or the one asked for.
    const bool adopting = !o.adopt_revision.empty();
    const std::string revision = adopting                     ? o.adopt_revision
                                 : o.results_revision.empty() ? std::string(REPOSE_RESULTS_REVISION)
                                                              : o.results_revision;
    FigureSet set;
    Plan plan;
    std::vector<std::string> warnings;
    try {
        set = load_figure_set(o.path);
        for (const auto& assignment : o.overrides) {
            const auto [path, value] = parse_assignment(assignment);
            set.set[path] = value;  // after the set's own "set": the command line wins
        }
        plan = plan_points(set, revision);  // the code that decides results, not the docs
        warnings = check_figure_needs(set, plan);
    } catch (const ConfigError& e) {
        std::string what = e.what();
        if (what.rfind(o.path, 0) != 0 && what.rfind("--set", 0) != 0) what = o.path + ": " + what;
        if (root) std::fprintf(stderr, "repose: figure-set error: %s\n", what.c_str());
        return 2;
    }
    const std::string out = fs::absolute(o.out_dir).lexically_normal().string();
    const std::string cache =
        fs::absolute(o.cache_dir.empty() ? out + "/cache" : o.cache_dir).lexically_normal().string();

    const PlanJobs plan_jobs_ = plan_jobs(plan, cache);
    // A report --so-far goes beside the complete one, never in its place; a set whose runs
    // are all done gets its complete report (drawn, like --results-revision's, from the cache).
    const bool so_far = o.so_far && !o.dry_run && jobs_missing(plan_jobs_) > 0;
    const std::string report_dir = so_far ? out + "/so_far" : out;

    const bool verified = !o.adoption_verified.empty();
    if (o.dry_run) {
        if (root) print_set_dry_run(plan, plan_jobs_, warnings, adopting, verified, cache, revision);
        return 0;
    }
    // --so-far: nothing is missing or run.
    if (revision != REPOSE_RESULTS_REVISION && !adopting && !o.so_far &&
        runs_missing_under(revision, plan_jobs_, cache, root))
        return 1;
    if (root && !prepare_report_dir(o, set, plan, warnings, report_dir, cache)) {
        world.active ? (void)mpi_broadcast(world, 1) : (void)0;
        return 1;
    }
    if (mpi_broadcast(world, 0) != 0) return 1;

    const RunnerOptions ro = runner_options(o, world);
    if (const int verdict = revision_warnings(o, plan_jobs_, cache, revision, ro, world, warnings)) return verdict;
    PlanOutcomes ran = o.so_far ? outcomes_so_far(plan, plan_jobs_) : run_plan(plan_jobs_, ro, world);
    if (!root) return 0;
    std::vector<PointOutcome>& points = ran.points;
    const std::vector<PointOutcome>& beds = ran.beds;
    const int signal = ran.signal;
    const std::size_t interrupted = ran.unfinished;
    if (!o.so_far && (signal || interrupted)) {
        std::fprintf(
            stderr,
            "repose figures: stopped%s with %zu runs unfinished (their checkpoints are in %s); no report written.\n"
            "repose figures: continue with the same command; finished runs are not run again\n",
            signal ? (signal == 15 ? " by SIGTERM" : " by SIGINT") : "", interrupted, cache.c_str());
        return signal ? 128 + signal : 1;
    }

    ReportInput in;
    in.set = &set;
    in.plan = &plan;
    in.points = points;
    in.beds = beds;
    in.warnings = warnings;
    in.ranks = world.size;
    in.jobs = ro.jobs;
    in.cache_dir = cache;
    in.results_revision = revision;
    in.so_far = so_far;
    in.shortcuts = shortcut_biases(set, plan, points);
    in.repeats = repeat_scatters(set, plan, points);
    if (!draw_figures(set, plan, points, report_dir, o.png_dpi, in)) return 1;
    in.session_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    write_report(in, report_dir);
    if (!so_far) {
        // The complete report replaces any report of the runs finished so far.
        std::error_code ec;
        fs::remove_all(out + "/so_far", ec);
    }
    return report_status(o, set, points, in, so_far, report_dir);
}

int run_figure_sets(const std::vector<std::string>& paths, const FigureSetSessionOptions& o, const MpiWorld& world) {
    if (paths.size() == 1) {
        FigureSetSessionOptions one = o;
        one.path = paths[0];
        return run_figure_set(one, world);
    }
    const bool root = world.rank == 0;
    const std::string out = fs::absolute(o.out_dir).lexically_normal().string();
    const std::string cache =
        fs::absolute(o.cache_dir.empty() ? out + "/cache" : o.cache_dir).lexically_normal().string();
    std::set<std::string> stems;
    for (const auto& path : paths)
        if (!stems.insert(fs::path(path).stem().string()).second) {
            if (root)
                std::fprintf(stderr,
                             "repose: error: two figure sets named %s: each writes to OUT/<file name>, so the names "
                             "must differ\n",
                             fs::path(path).stem().c_str());
            return 2;
        }
    // Every set's plan under the revision its keys carry, for the dry run's total (every run
    // once, whichever sets share it: its cache directory is its key) and the one adoption check.
    const bool adopting = !o.adopt_revision.empty();
    const std::string revision = adopting                     ? o.adopt_revision
                                 : o.results_revision.empty() ? std::string(REPOSE_RESULTS_REVISION)
                                                              : o.results_revision;
    std::vector<PlanJobs> plans(paths.size());
    std::vector<bool> planned(paths.size(), false);
    for (std::size_t i = 0; i < paths.size(); ++i) {
        try {
            FigureSet set = load_figure_set(paths[i]);
            for (const auto& assignment : o.overrides) {
                const auto [key, value] = parse_assignment(assignment);
                set.set[key] = value;
            }
            plans[i] = plan_jobs(plan_points(set, revision), cache);
            planned[i] = true;
        } catch (const ConfigError&) {
            // run_figure_set says why, in its turn
        }
    }
    const int pick = campaign_adoption_set(plans, planned, cache, revision);
    std::string adoption;
    if (adopting && !o.dry_run && !o.so_far) {
        if (pick < 0) {
            if (root)
                std::fprintf(stderr,
                             "repose: error: --adopt-revision %s: no point of these %zu sets is in the cache %s under "
                             "that revision: nothing to verify this build (results revision %s) against\n",
                             revision.c_str(), paths.size(), cache.c_str(), REPOSE_RESULTS_REVISION);
            return 1;
        }
        const int verdict = adopt_or_refuse(plans[pick], cache, revision, o, runner_options(o, world), world, adoption);
        if (verdict) return verdict;
    }

    auto set_options = [&](std::size_t i) { return set_session_options(o, paths[i], out, cache, adoption); };
    if (!o.dry_run && !o.so_far) {
        // Every set's runs as one pool, each once: set by set in the order given (each set's
        // beds, then its longest runs first), a core that the set cannot use taking the next
        // set's runs, so that no core waits at the end of a set for its last run; then each set
        // draws its figures from the cache.
        const PlanJobs pool = campaign_pool(plans, planned);
        if (root && !o.quiet)
            std::fprintf(stderr, "repose figures: %zu sets: %zu runs and beds, each once, in one pool; cache %s\n",
                         paths.size(), pool.jobs.size(), cache.c_str());
        const PlanOutcomes ran = run_plan(pool, runner_options(o, world), world);
        if (ran.signal || ran.unfinished)
            return stopped_campaign(paths, plans, planned, ran, root, out, cache, o, world, set_options);
    }

    std::map<std::string, std::pair<double, bool>> runs;  // dir -> (estimate, cached)
    std::map<std::string, const RunJob*> run_jobs_by_dir;
    int status = 0;
    for (std::size_t i = 0; i < paths.size(); ++i) {
        if (root && o.dry_run) std::printf("== %s\n", paths[i].c_str());
        const int rc = run_figure_set(set_options(i), world);
        if (rc >= 128) return rc;  // stopped: the same command continues
        if (rc != 0 && status == 0) status = rc;
        if (!o.dry_run || rc != 0 || !planned[i]) continue;
        const std::vector<bool> done = jobs_done(plans[i]);
        for (std::size_t k = 0; k < plans[i].jobs.size(); ++k) {
            const RunJob& job = plans[i].jobs[k];
            // A bed shared by two sets is left while either set still needs it.
            const auto it = runs.find(job.dir);
            runs[job.dir] = {job.cost_estimate, done[k] && (it == runs.end() || it->second.second)};
            run_jobs_by_dir.emplace(job.dir, &job);
        }
    }
    if (root && !o.dry_run) write_summary(paths, out, o.quiet);
    if (root && o.dry_run) print_campaign_total(paths, plans, runs, run_jobs_by_dir, adopting, pick, cache, revision);
    return status;
}

}  // namespace repose

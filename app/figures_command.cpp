// `repose figures`: a figure set from JSON to its report. Plan (every point checked before
// anything runs) -> runs (cached by key, in parallel, over MPI ranks) -> figures -> report.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "commands.hpp"
#include "engine/json_reader.hpp"
#include "engine/scene_json.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "render/offscreen_canvas.hpp"
#include "report/figure_data.hpp"
#include "report/figure_plot.hpp"
#include "report/figure_set.hpp"
#include "report/mpi_world.hpp"
#include "report/point_plan.hpp"
#include "report/point_runner.hpp"
#include "report/report_writer.hpp"
#include "version.hpp"

namespace fs = std::filesystem;

namespace repose {

namespace {

// Deals jobs to ranks, largest first, each to the least loaded rank: the same on every rank.
std::vector<int> deal(const std::vector<double>& costs, int ranks) {
    std::vector<std::size_t> order(costs.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return costs[a] > costs[b]; });
    std::vector<double> load(std::size_t(ranks), 0.0);
    std::vector<int> owner(costs.size(), 0);
    for (auto k : order) {
        const int r = int(std::min_element(load.begin(), load.end()) - load.begin());
        owner[k] = r;
        load[std::size_t(r)] += std::max(costs[k], 1.0);
    }
    return owner;
}

double result_wall_s(const nlohmann::json& r) {
    double s = 0;
    if (r.is_object() && r.contains("cost") && r["cost"].contains("wall_seconds"))
        for (const auto& [k, v] : r["cost"]["wall_seconds"].items())
            if (v.is_number()) s += v.get<double>();
    return s;
}

const char* status_name(JobOutcome::Status s) {
    switch (s) {
        case JobOutcome::cached: return "cached";
        case JobOutcome::ran: return "ran";
        case JobOutcome::failed: return "failed";
        case JobOutcome::interrupted: return "interrupted";
        default: return "not_run";
    }
}

JobOutcome::Status status_of(const std::string& s) {
    if (s == "cached") return JobOutcome::cached;
    if (s == "ran") return JobOutcome::ran;
    if (s == "failed") return JobOutcome::failed;
    if (s == "interrupted") return JobOutcome::interrupted;
    return JobOutcome::not_run;
}

// How far a checkpointed run is, for a long set's --dry-run: "checkpoint: measure 12 % (2.2 of
// 18 s)". Falls back to the bare state when the checkpoint cannot be read.
std::string checkpoint_state(const std::string& path, const Scene* scene) {
    try {
        const Checkpoint c = read_checkpoint(path);
        const RunCursor cursor = cursor_from_json(c.header.at("cursor"));
        const double done_s = c.engine.time_s - cursor.phase_start_s;
        const double rev = scene ? revolution_s(scene->drum.omega_rpm) : NAN;
        char text[96];
        if (scene && (cursor.phase == RunCursor::transient || cursor.phase == RunCursor::measure)) {
            const double total = (cursor.phase == RunCursor::transient ? scene->phases.transient_rev : scene->phases.measure_rev) * rev;
            std::snprintf(text, sizeof text, "checkpoint: %s %.0f %% (%.3g of %.3g s)", cursor.phase == RunCursor::transient ? "transient" : "measure",
                          100 * done_s / total, done_s, total);
        } else {
            std::snprintf(text, sizeof text, "checkpoint: t = %.3g s", c.engine.time_s);  // a bed: settling
        }
        return text;
    } catch (const std::exception&) {
        return "checkpoint (resumes)";
    }
}

void print_plan(const Plan& plan, const std::vector<RunJob>& jobs, std::size_t bed_jobs, const std::vector<std::string>& warnings) {
    std::printf("%zu points, %zu shared settled beds\n", plan.points.size(), plan.beds.size());
    for (std::size_t k = 0; k < jobs.size(); ++k) {
        const JobOutcome o = outcome_on_disk(jobs[k].dir, false);
        const std::string checkpoint = jobs[k].dir + "/checkpoint/state.ckpt";
        const std::string state = o.status == JobOutcome::cached ? "cached"
                                  : o.status == JobOutcome::failed ? "failed before"
                                  : fs::exists(checkpoint) ? checkpoint_state(checkpoint, k < bed_jobs ? nullptr : &plan.points[k - bed_jobs].scene)
                                                           : "to run";
        if (k < bed_jobs)
            std::printf("  bed   %-16s %-20s ~%.3g particle-steps\n", fs::path(jobs[k].dir).filename().c_str(), state.c_str(), jobs[k].cost_estimate);
        else {
            const PlannedPoint& p = plan.points[k - bed_jobs];
            const DrumSpec& d = p.scene.drum;
            std::printf("  point %-16s %-20s ~%.0f grains, %.3g s simulated, ~%.3g particle-steps, %s, %s  %s\n", p.key.c_str(), state.c_str(),
                        p.particles_estimate, p.simulated_s, p.cost_estimate, p.scene.preset.c_str(),
                        d.periodic_axis ? "periodic slab" : d.mirror_axis ? "half drum" : "whole drum", p.label.c_str());
        }
    }
    double total = 0;
    for (const auto& j : jobs) total += j.cost_estimate;
    std::printf("estimated total: %.3g particle-steps, about %.2g core-hours at 1e7 particle-steps/s per core\n", total, total / 1e7 / 3600);
    for (const auto& w : warnings) std::printf("warning: %s\n", w.c_str());
}

}  // namespace

int figures_command(const FiguresOptions& o, int* argc, char*** argv) {
    const auto t0 = std::chrono::steady_clock::now();
    MpiWorld world = mpi_start(argc, argv);
    const bool root = world.rank == 0;
    struct Finish {
        MpiWorld& w;
        ~Finish() { mpi_finish(w); }
    } finish{world};
    const std::string prefix = world.size > 1 ? "[rank " + std::to_string(world.rank) + "] " : "";

    // Keys name the build whose code made the results: this one, or the one asked for.
    const std::string revision = o.results_revision.empty() ? std::string(REPOSE_RESULTS_REVISION) : o.results_revision;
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
    const std::string cache = fs::absolute(o.cache_dir.empty() ? out + "/cache" : o.cache_dir).lexically_normal().string();

    // Jobs: the beds first (they unblock points), then the points.
    std::vector<RunJob> jobs;
    for (const PlannedBed& b : plan.beds) jobs.push_back({cache + "/beds/" + b.key, b.document, "settled bed " + b.key, b.cost_estimate, -1, ""});
    const std::size_t bed_jobs = jobs.size();
    for (const PlannedPoint& p : plan.points) {
        RunJob j{cache + "/points/" + p.key, p.document, p.label, p.cost_estimate, -1, ""};
        if (p.bed >= 0) {
            j.depends = p.bed;
            j.document["fill"]["from_bed"] = jobs[std::size_t(p.bed)].dir + "/settled_bed.vtp";
        }
        jobs.push_back(std::move(j));
    }
    if (o.dry_run) {
        if (root) print_plan(plan, jobs, bed_jobs, warnings);
        return 0;
    }
    if (revision != REPOSE_RESULTS_REVISION) {
        // This build's code is not the one that made them: it may draw its runs, never add to them.
        std::size_t missing = 0;
        for (const auto& j : jobs) missing += outcome_on_disk(j.dir, false).status != JobOutcome::cached;
        if (missing) {
            if (root)
                std::fprintf(stderr,
                             "repose: error: --results-revision %s: %zu of %zu runs are not in the cache %s for that revision, and "
                             "this build (results revision %s) cannot make them; run the set with a build of that revision "
                             "(--dry-run lists them)\n",
                             revision.c_str(), missing, jobs.size(), cache.c_str(), REPOSE_RESULTS_REVISION);
            return 1;
        }
    }
    if (root) {
        for (const auto& w : warnings) std::fprintf(stderr, "repose figures: warning: %s\n", w.c_str());
        std::error_code ec;
        fs::create_directories(out + "/figures", ec);
        if (ec) {
            std::fprintf(stderr, "repose: error: --out %s: cannot create the directory (%s)\n", out.c_str(), ec.message().c_str());
            world.active ? (void)mpi_broadcast(world, 1) : (void)0;
            return 1;
        }
        // An interrupted session must not leave an earlier report that looks complete.
        for (const char* f : {"report.html", "report.md", "values.json", "measured_presets.json"}) fs::remove(out + "/" + f, ec);
        if (!o.quiet)
            std::fprintf(stderr, "repose figures: %s: %zu points, %zu shared beds; cache %s\n", set.name.c_str(), plan.points.size(),
                         plan.beds.size(), cache.c_str());
    }
    if (mpi_broadcast(world, 0) != 0) return 1;

    RunnerOptions ro;
    ro.program = fs::read_symlink("/proc/self/exe").string();
    ro.jobs = o.jobs > 0 ? o.jobs : default_jobs(world.local_size);
    ro.checkpoint_every_minutes = o.checkpoint_every_minutes;
    ro.retry_failed = o.retry_failed;
    ro.quiet = o.quiet;
    ro.prefix = prefix;

    std::vector<JobOutcome> outcomes(jobs.size());
    std::vector<bool> mine(jobs.size(), world.size == 1);
    int stop_signal = 0;
    if (world.size == 1) {
        outcomes = run_jobs(jobs, ro, stop_signal);
    } else {
        // Beds, a barrier (points need beds another rank may settle; the cache lies on a file
        // system every rank sees), then points.
        std::vector<double> bed_cost, point_cost;
        for (std::size_t k = 0; k < jobs.size(); ++k) (k < bed_jobs ? bed_cost : point_cost).push_back(jobs[k].cost_estimate);
        const auto bed_owner = deal(bed_cost, world.size), point_owner = deal(point_cost, world.size);
        std::vector<RunJob> my_beds, my_points;
        std::vector<std::size_t> bed_index, point_index;
        for (std::size_t k = 0; k < bed_jobs; ++k)
            if (bed_owner[k] == world.rank) my_beds.push_back(jobs[k]), bed_index.push_back(k), mine[k] = true;
        for (std::size_t k = bed_jobs; k < jobs.size(); ++k)
            if (point_owner[k - bed_jobs] == world.rank) {
                RunJob j = jobs[k];
                if (j.depends >= 0) j.needs_file = j.document["fill"]["from_bed"].get<std::string>();
                j.depends = -1;
                my_points.push_back(j), point_index.push_back(k), mine[k] = true;
            }
        auto r1 = run_jobs(my_beds, ro, stop_signal);
        for (std::size_t k = 0; k < r1.size(); ++k) outcomes[bed_index[k]] = r1[k];
        mpi_barrier(world);
        if (!stop_signal) {
            auto r2 = run_jobs(my_points, ro, stop_signal);
            for (std::size_t k = 0; k < r2.size(); ++k) outcomes[point_index[k]] = r2[k];
        }
    }

    // Gather every rank's outcomes (and its results, so no shared file system is needed for them).
    nlohmann::json mine_json = {{"signal", stop_signal}, {"jobs", nlohmann::json::array()}};
    for (std::size_t k = 0; k < jobs.size(); ++k) {
        if (!mine[k]) continue;
        nlohmann::json result = nullptr;
        if (k >= bed_jobs && (outcomes[k].status == JobOutcome::ran || outcomes[k].status == JobOutcome::cached)) {
            try {
                std::ifstream in(jobs[k].dir + "/result.json");
                result = nlohmann::json::parse(in);
            } catch (const std::exception& e) {
                outcomes[k].status = JobOutcome::failed;
                outcomes[k].message = std::string("unreadable result.json: ") + e.what();
            }
        }
        mine_json["jobs"].push_back({{"index", k}, {"status", status_name(outcomes[k].status)}, {"wall_s", outcomes[k].wall_s},
                                     {"message", outcomes[k].message}, {"result", result}});
    }
    const auto gathered = mpi_gather(world, mine_json.dump());
    if (!root) return 0;

    std::vector<PointOutcome> points(plan.points.size()), beds(plan.beds.size());
    int signal = 0;
    std::size_t interrupted = 0;
    for (const auto& text : gathered) {
        const auto j = nlohmann::json::parse(text);
        signal = std::max(signal, j["signal"].get<int>());
        for (const auto& e : j["jobs"]) {
            const std::size_t k = e["index"].get<std::size_t>();
            const auto status = status_of(e["status"].get<std::string>());
            PointOutcome po;
            po.ok = status == JobOutcome::ran || status == JobOutcome::cached;
            po.cached = status == JobOutcome::cached;
            po.message = status == JobOutcome::failed ? e["message"].get<std::string>() : status_name(status);
            po.dir = jobs[k].dir;
            po.result = e["result"];
            po.wall_s = po.result.is_object() ? result_wall_s(po.result) : e["wall_s"].get<double>();
            if (status == JobOutcome::interrupted || status == JobOutcome::not_run) ++interrupted;
            if (k < bed_jobs)
                beds[k] = po;
            else
                points[k - bed_jobs] = po;
        }
    }
    if (signal || interrupted) {
        std::fprintf(stderr,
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
    try {
        for (const FigureSpec& f : set.figures) {
            FigureData d = figure_data(f, plan, points);
            FigureFiles files;
            if (f.kind == FigureKind::images) {
                int n = 0;
                for (const auto& im : d.images) {
                    const std::string name = "figures/" + f.id + "_" + std::to_string(n++) + "_" + im.view + ".png";
                    std::error_code ec;
                    fs::copy_file(im.source, out + "/" + name, fs::copy_options::overwrite_existing, ec);
                    if (ec) {
                        d.notes.push_back("image missing: " + im.source + " (" + ec.message() + ")");
                        continue;
                    }
                    files.images.emplace_back(im.point + ": " + im.view + " view", name);
                }
            } else {
                for (const auto& file : write_figure_files(d, set.chart_width_px, set.chart_height_px, out + "/figures"))
                    files.charts.push_back("figures/" + file);
            }
            in.figures.push_back(std::move(d));
            in.files.push_back(std::move(files));
        }
    } catch (const RenderError& e) {
        std::fprintf(stderr, "repose: error: drawing the figures: %s\n", e.what());
        return 1;
    }
    in.session_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    write_report(in, out);
    std::size_t failed = 0, empty = 0;
    for (const auto& p : points) failed += !p.ok;
    for (const auto& f : in.figures) empty += f.empty;
    if (!o.quiet && failed) std::fprintf(stderr, "repose figures: %zu of %zu points failed (see the report)\n", failed, points.size());
    if (!o.quiet && empty) std::fprintf(stderr, "repose figures: %zu figures have no simulated data (see the report)\n", empty);
    std::fprintf(stderr, "repose figures: report %s/report.html (also report.md, values.json)\n", out.c_str());
    return failed ? 4 : 0;
}

}  // namespace repose

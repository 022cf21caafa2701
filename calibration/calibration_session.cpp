#include "calibration_session.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "calibration/calibration_report.hpp"
#include "render/offscreen_canvas.hpp"
#include "study/plan_runs.hpp"
#include "study/point_plan.hpp"
#include "results/run_result.hpp"
#include "scene/json_reader.hpp"
#include "version.hpp"

namespace fs = std::filesystem;

namespace repose {

namespace {

std::string sweep_name(std::size_t evaluation, std::size_t group) {
    return "e" + std::to_string(evaluation) + "_c" + std::to_string(group);
}

// A study in code: one sweep (one point) per evaluation and condition group.
StudySpec batch_study(const CalibrationSpec& spec, const std::vector<std::vector<double>>& batch,
                      std::size_t first_index) {
    StudySpec set;
    set.name = spec.name;
    set.base = spec.base;
    for (std::size_t k = 0; k < batch.size(); ++k)
        for (std::size_t g = 0; g < spec.groups.size(); ++g) {
            SweepSpec s;
            s.name = sweep_name(first_index + k, g);
            const ConditionGroup& group = spec.groups[g];
            for (auto it = group.at.begin(); it != group.at.end(); ++it) s.set[it.key()] = it.value();
            s.set["analysis.needs"] = group.needs;
            for (std::size_t j = 0; j < spec.parameters.size(); ++j)
                s.set[spec.parameters[j].key] = spec.parameters[j].scene_value(batch[k][j]);
            set.sweeps.push_back(std::move(s));  // no "vary": one point, the sweep's scene
        }
    return set;
}

double bed_core_s(const std::string& dir) {
    try {
        std::ifstream in(dir + "/result.json");
        return result_wall_s(read_run_result(nlohmann::json::parse(in)));
    } catch (const std::exception&) {
        return 0;
    }
}

// The dry run's account of the next batch: its stage, its parameter vectors, its plan.
void print_next_batch(const CalibrationSpec& spec, const ResponseSurfaceSearch& search,
                      const std::vector<std::vector<double>>& batch, std::size_t first, const Plan& plan,
                      const PlanJobs& jobs) {
    std::printf(
        "next: %s of %zu evaluation(s) at %zu condition(s), %zu evaluation(s) done before it (from the "
        "cache)\n",
        search.proposed_stage().c_str(), batch.size(), spec.groups.size(), first);
    for (std::size_t k = 0; k < batch.size(); ++k) {
        std::printf("  evaluation %zu:", first + k);
        for (std::size_t j = 0; j < spec.parameters.size(); ++j)
            std::printf(" %s = %.6g", spec.parameters[j].key.c_str(), spec.parameters[j].scene_value(batch[k][j]));
        std::printf("\n");
    }
    print_plan(plan, jobs, {});
}

// A batch's evaluations from its points' results, and a record of each (keys, status, model,
// cost: a point or a bed two evaluations share counts once).
std::vector<Evaluation> batch_evaluations(const CalibrationSpec& spec, const Plan& plan, const PlanOutcomes& ran,
                                          std::size_t batch_size, std::size_t first,
                                          const std::map<std::string, std::size_t>& point_of_sweep,
                                          std::set<std::string>& beds_counted, CalibrationOutcome& out) {
    std::vector<Evaluation> evaluations;
    for (std::size_t k = 0; k < batch_size; ++k) {
        Evaluation e;
        e.values.assign(spec.targets.size(), Measured{});
        EvaluationRecord rec;
        for (std::size_t g = 0; g < spec.groups.size(); ++g) {
            const std::size_t i = point_of_sweep.at(sweep_name(first + k, g));
            const PlannedPoint& p = plan.points[i];
            const PointOutcome& po = ran.points[i];
            rec.point_keys.push_back(p.key);
            rec.point_dirs.push_back(po.dir);
            rec.status.push_back(po.ok ? (po.cached ? "cached" : "ran") : "failed: " + po.message);
            const RunResult& result = po.result;
            rec.not_dynamic.push_back(po.ok && !result.has_dynamic_angle() ? result.regime_text() : "");
            rec.models.push_back(p.scene.drum.periodic_axis ? "periodic slab"
                                 : p.scene.drum.mirror_axis ? "half drum"
                                                            : "whole drum");
            rec.estimated_particle_steps += p.cost_estimate;
            rec.from_cache += po.cached;
            // A point two evaluations share (the same scene) costs once.
            bool first_use = true;
            for (std::size_t k2 = 0; k2 < k; ++k2)
                for (std::size_t g2 = 0; g2 < spec.groups.size(); ++g2)
                    first_use = first_use && point_of_sweep.at(sweep_name(first + k2, g2)) != i;
            for (const auto& earlier : out.records)
                for (const auto& key : earlier.point_keys) first_use = first_use && key != p.key;
            if (po.ok && first_use) rec.core_s += result_wall_s(po.result);
            if (p.bed >= 0 && beds_counted.insert(plan.beds[std::size_t(p.bed)].key).second)
                rec.core_s += bed_core_s(ran.beds[std::size_t(p.bed)].dir);
            if (!po.ok) continue;
            for (std::size_t t : spec.groups[g].targets) e.values[t] = spec.targets[t].quantity->read(po.result);
        }
        e.cost_core_s = rec.core_s;
        evaluations.push_back(std::move(e));
        out.records.push_back(std::move(rec));
    }
    return evaluations;
}

}  // namespace

CalibrationOutcome run_calibration(const CalibrationSpec& spec, ResponseSurfaceSearch& search,
                                   const CalibrationSessionOptions& o, const MpiWorld& world) {
    CalibrationOutcome out;
    std::set<std::string> beds_counted;  // a bed's cost counts once, for the first evaluation that used it
    const bool root = world.rank == 0;
    for (;;) {
        const auto batch = search.propose();
        if (batch.empty()) break;
        const std::size_t first = search.history().size();
        const Plan plan = plan_study(batch_study(spec, batch, first), o.revision);
        const PlanJobs jobs = plan_jobs(plan, o.cache_dir);
        std::map<std::string, std::size_t> point_of_sweep;
        for (std::size_t i = 0; i < plan.points.size(); ++i)
            for (const auto& s : plan.points[i].sweeps) point_of_sweep[s] = i;

        if (o.dry_run && jobs_missing(jobs) > 0) {
            if (root) print_next_batch(spec, search, batch, first, plan, jobs);
            out.dry_run_stopped = true;
            out.estimated_core_s_next = plan_cost(jobs, false) / kPlanningParticleStepsPerCoreSecond;
            out.estimated_core_s_per_evaluation =
                plan_cost(jobs, true) / kPlanningParticleStepsPerCoreSecond / double(batch.size());
            out.next_batch_size = batch.size();
            return out;
        }
        if (!o.dry_run && !o.own_revision.empty() && o.revision != o.own_revision && out.adoption.empty()) {
            // Another build's cache, continued: the first batch (replayed from it) shows
            // whether this build gives the same bits before it adds a run under that revision.
            int verdict = 0;
            if (root) {
                int stop = 0;
                const AdoptionCheck check =
                    verify_adoption(jobs, o.cache_dir, o.revision, o.own_revision, o.runner, stop);
                out.adoption = check.message;
                verdict = stop ? 128 + stop : check.ok ? 0 : 1;
            }
            verdict = mpi_broadcast(world, verdict);
            if (verdict >= 128) {
                out.signal = verdict - 128;
                return out;
            }
            if (verdict) {
                out.adoption_refused = true;
                return out;
            }
        }
        // Everything is cached here (a dry run stopped above otherwise), so this runs
        // nothing: it reads the cache through the same path as a real session.
        const PlanOutcomes ran = run_plan(jobs, o.runner, world);
        if (ran.signal || ran.unfinished) {
            out.signal = ran.signal;
            out.unfinished = ran.unfinished;
            return out;
        }

        search.observe(batch_evaluations(spec, plan, ran, batch.size(), first, point_of_sweep, beds_counted, out));
    }
    return out;
}

namespace {

CalibrationSessionOptions session_options(const CalibrationFileOptions& o, const std::string& out,
                                          const MpiWorld& world) {
    CalibrationSessionOptions so;
    so.cache_dir = fs::absolute(o.cache_dir.empty() ? out + "/cache" : o.cache_dir).lexically_normal().string();
    so.revision = o.adopt_revision.empty() ? std::string(REPOSE_RESULTS_REVISION) : o.adopt_revision;
    so.own_revision = REPOSE_RESULTS_REVISION;
    so.dry_run = o.dry_run;
    so.runner.program = o.program.empty() ? fs::read_symlink("/proc/self/exe").string() : o.program;
    so.runner.jobs = o.jobs > 0 ? o.jobs : default_jobs(world.local_size);
    so.runner.checkpoint_every_minutes = o.checkpoint_every_minutes;
    so.runner.progress_every_minutes = o.progress_every_minutes;
    so.runner.retry_failed = o.retry_failed;
    so.runner.quiet = o.quiet;
    so.runner.command = "repose calibrate";
    so.runner.prefix = world.size > 1 ? "[rank " + std::to_string(world.rank) + "] " : "";

    return so;
}

// The dry run's estimate of the whole search (or that it has ended, all in the cache).
void print_dry_run_estimate(const CalibrationSpec& spec, const ResponseSurfaceSearch& search,
                            const CalibrationOutcome& outcome) {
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
}

// What the calibration found, on stderr, and its exit status.
int calibration_status(const CalibrationSpec& spec, const ResponseSurfaceSearch& search, const std::string& out,
                       const nlohmann::json& written) {
    const auto& fit = search.fit();
    if (search.has_fit()) {
        for (std::size_t j = 0; j < spec.parameters.size(); ++j)
            std::fprintf(
                stderr, "repose calibrate: %s = %.5g %s\n", spec.parameters[j].name().c_str(), fit.theta[j],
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
        case SearchState::targets_missed: return 6;
        default: return 4;
    }
}

}  // namespace

int run_calibration_file(const CalibrationFileOptions& o, const MpiWorld& world) {
    const auto t0 = std::chrono::steady_clock::now();
    const bool root = world.rank == 0;
    CalibrationSpec spec;
    try {
        spec = load_calibration(o.path);
    } catch (const ConfigError& e) {
        if (root) std::fprintf(stderr, "repose: calibration error: %s\n", e.what());
        return 2;
    }
    const std::string out = fs::absolute(o.out_dir).lexically_normal().string();
    const CalibrationSessionOptions so = session_options(o, out, world);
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
    if (!root) return outcome.adoption_refused ? 1 : 0;
    if (outcome.adoption_refused) {
        std::fprintf(stderr, "repose: error: --adopt-revision %s: %s\n", so.revision.c_str(), outcome.adoption.c_str());
        return 1;
    }
    if (!outcome.adoption.empty() && !o.quiet)
        std::fprintf(stderr, "repose calibrate: --adopt-revision %s: %s\n", so.revision.c_str(),
                     outcome.adoption.c_str());
    if (o.dry_run) {
        print_dry_run_estimate(spec, search, outcome);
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
    return calibration_status(spec, search, out, written);
}

}  // namespace repose

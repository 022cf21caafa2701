#include "plan_runs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "engine/run_phases.hpp"
#include "io/checkpoint.hpp"
#include "results/run_result.hpp"
#include "scene/json_reader.hpp"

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

const char* status_name(JobOutcome::Status s) {
    switch (s) {
        case JobOutcome::cached: return "cached";
        case JobOutcome::ran: return "ran";
        case JobOutcome::failed: return "failed";
        case JobOutcome::interrupted: return "interrupted";
        case JobOutcome::not_needed: return "not_needed";
        default: return "not_run";
    }
}

JobOutcome::Status status_of(const std::string& s) {
    if (s == "cached") return JobOutcome::cached;
    if (s == "ran") return JobOutcome::ran;
    if (s == "failed") return JobOutcome::failed;
    if (s == "interrupted") return JobOutcome::interrupted;
    if (s == "not_needed") return JobOutcome::not_needed;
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
            const PhaseSpec& ph = scene->phases;  // an accuracy-driven phase: of its ceiling
            const double total =
                (cursor.phase == RunCursor::transient ? std::max(ph.transient_rev, ph.transient_max_rev)
                                                      : std::max(ph.measure_rev, ph.measure_max_rev)) *
                rev;
            std::snprintf(text, sizeof text, "checkpoint: %s %.0f %% (%.3g of %.3g s)",
                          cursor.phase == RunCursor::transient ? "transient" : "measure", 100 * done_s / total, done_s,
                          total);
        } else {
            std::snprintf(text, sizeof text, "checkpoint: t = %.3g s", c.engine.time_s);  // a bed: settling
        }
        return text;
    } catch (const std::exception&) {
        return "checkpoint (resumes)";
    }
}

}  // namespace

namespace {

double wall_of(const RunResult& r) {
    double s = 0;
    if (r.cost.wall_seconds)
        for (const auto& [phase, seconds] : *r.cost.wall_seconds)
            if (std::isfinite(seconds)) s += seconds;
    return s;
}

// NaN unless every phase the record times has its CPU seconds.
double cpu_of(const RunResult& r) {
    if (!r.cost.cpu_seconds || !r.cost.wall_seconds) return NAN;
    double s = 0;
    for (const auto& [phase, seconds] : *r.cost.wall_seconds) {
        const auto it = r.cost.cpu_seconds->find(phase);
        if (it == r.cost.cpu_seconds->end()) return NAN;
        s += it->second;  // NaN: not measured
    }
    return s;
}

}  // namespace

double result_core_s(const RunResult& r) {
    const double cpu = cpu_of(r);
    if (std::isfinite(cpu)) return cpu;
    const double wall = wall_of(r) * std::max(1, r.cost.threads);
    return wall > 0 ? wall : NAN;
}

double result_wall_s(const RunResult& r) { return wall_of(r); }

MeasuredCost measured_cost(const std::vector<const RunJob*>& jobs) {
    MeasuredCost m;
    for (const RunJob* job : jobs) {
        const JobOutcome o = outcome_on_disk(*job, false);
        if (o.status != JobOutcome::cached && !o.cost_recorded) continue;
        RunResult r;
        try {
            r = read_run_result(read_json_file(job->dir + "/result.json"));
        } catch (const std::exception&) {
            continue;  // outcome_on_disk read it; a file changed since is not counted
        }
        const double core_s = result_core_s(r);
        const double steps = r.particles_number() * r.steps_number();
        if (!(core_s > 0) || !std::isfinite(steps)) continue;
        ++m.runs;
        if (!std::isfinite(cpu_of(r))) ++m.runs_by_wall;
        m.core_seconds += core_s;
        m.particle_steps += steps;
    }
    return m;
}

std::string measured_cost_line(const MeasuredCost& m, double left_particle_steps) {
    if (m.runs == 0) return "";
    char how[128] = "";
    if (m.runs_by_wall == m.runs)
        std::snprintf(how, sizeof how, "wall time x threads");
    else if (m.runs_by_wall == 0)
        std::snprintf(how, sizeof how, "CPU time");
    else
        std::snprintf(how, sizeof how, "CPU time; %zu by wall time x threads, from before it was counted",
                      m.runs_by_wall);
    char line[640];
    std::snprintf(line, sizeof line,
                  "measured: %zu finished runs took %.3g core-hours by their own cost records (%s; %.3g "
                  "particle-steps, %.2g particle-steps/s per core); what is left would take about %.3g core-hours "
                  "at that pace",
                  m.runs, m.core_seconds / 3600, how, m.particle_steps, m.particle_steps / m.core_seconds,
                  left_particle_steps / (m.particle_steps / m.core_seconds) / 3600);
    return line;
}

PlanJobs plan_jobs(const Plan& plan, const std::string& cache) {
    PlanJobs out;
    for (const PlannedBed& b : plan.beds)
        out.jobs.push_back({cache + "/beds/" + b.key, b.document, "settled bed " + b.key, b.cost_estimate, -1, "", 0,
                            "settled_bed.vtp"});
    out.bed_jobs = out.jobs.size();
    for (const PlannedPoint& p : plan.points) {
        RunJob j{cache + "/points/" + p.key, p.document, p.label, p.cost_estimate, -1, ""};
        if (p.bed >= 0) {
            j.depends = p.bed;
            j.document["fill"]["from_bed"] = out.jobs[std::size_t(p.bed)].dir + "/settled_bed.vtp";
        }
        out.jobs.push_back(std::move(j));
    }
    return out;
}

namespace {

bool done_or_not_needed(JobOutcome::Status s) { return s == JobOutcome::cached || s == JobOutcome::not_needed; }

}  // namespace

std::vector<bool> jobs_done(const PlanJobs& jobs) {
    std::vector<bool> done;
    for (const auto& o : outcomes_on_disk(jobs.jobs, false)) done.push_back(done_or_not_needed(o.status));
    return done;
}

std::size_t jobs_missing(const PlanJobs& jobs) {
    const std::vector<bool> done = jobs_done(jobs);
    return std::size_t(std::count(done.begin(), done.end(), false));
}

double plan_cost(const PlanJobs& jobs, bool all) {
    const std::vector<bool> done = jobs_done(jobs);
    double total = 0;
    for (std::size_t k = 0; k < jobs.jobs.size(); ++k)
        if (all || !done[k]) total += jobs.jobs[k].cost_estimate;
    return total;
}

namespace {

// What the cache holds of job k, in the dry run's words: "cached", "failed before", "cache
// rejected", "checkpoint: ..." (how far) or "to run".
std::string job_state(const Plan& plan, const PlanJobs& pj, std::size_t k, const JobOutcome& o) {
    const std::string checkpoint = pj.jobs[k].dir + "/checkpoint/state.ckpt";
    return o.status == JobOutcome::cached       ? "cached"
           : o.status == JobOutcome::not_needed ? "not needed"
           : o.status == JobOutcome::failed     ? "failed before"
           : o.cost_recorded                    ? "to run (its bed is not kept)"
           : !o.message.empty()                 ? "cache rejected"
           : fs::exists(checkpoint)
               ? checkpoint_state(checkpoint, k < pj.bed_jobs ? nullptr : &plan.points[k - pj.bed_jobs].scene)
               : "to run";
}

}  // namespace

PlanOutcomes outcomes_so_far(const Plan& plan, const PlanJobs& pj) {
    PlanOutcomes out;
    out.points.resize(pj.jobs.size() - pj.bed_jobs);
    out.beds.resize(pj.bed_jobs);
    const std::vector<JobOutcome> on_disk = outcomes_on_disk(pj.jobs, false);
    for (std::size_t k = 0; k < pj.jobs.size(); ++k) {
        const JobOutcome& o = on_disk[k];
        PointOutcome po;
        po.dir = pj.jobs[k].dir;
        if (o.status == JobOutcome::cached && k >= pj.bed_jobs) {
            try {
                po.result = read_run_result(read_json_file(po.dir + "/result.json"));
                po.ok = po.cached = true;
                po.wall_s = result_wall_s(po.result);
            } catch (const std::exception& e) {
                // outcome_on_disk read it; a file changed since is not drawn
                po.pending = true;
                po.message = std::string("result.json changed while it was read: ") + e.what();
            }
        } else if (o.status == JobOutcome::cached) {
            po.ok = po.cached = true;
        } else if (o.status == JobOutcome::not_needed) {
            po.ok = po.not_needed = true;  // its points are done; it is not settled again
            po.message = o.message;
        } else if (o.status == JobOutcome::failed) {
            po.message = o.message;
        } else {
            po.pending = true;
            po.message = job_state(plan, pj, k, o);
            if (po.message == "to run") po.message = "not run yet";
            ++out.unfinished;
        }
        (k < pj.bed_jobs ? out.beds[k] : out.points[k - pj.bed_jobs]) = std::move(po);
    }
    return out;
}

void print_plan(const Plan& plan, const PlanJobs& pj, const std::vector<std::string>& warnings) {
    const auto& jobs = pj.jobs;
    const std::size_t bed_jobs = pj.bed_jobs;
    std::printf("%zu points, %zu shared settled beds\n", plan.points.size(), plan.beds.size());
    std::vector<std::string> rejected;  // "DIR: why", listed after the plan
    const std::vector<JobOutcome> on_disk = outcomes_on_disk(jobs, false);
    for (std::size_t k = 0; k < jobs.size(); ++k) {
        const JobOutcome& o = on_disk[k];
        if (o.status == JobOutcome::not_run && !o.message.empty()) rejected.push_back(jobs[k].dir + ": " + o.message);
        const std::string state = job_state(plan, pj, k, o);
        if (k < bed_jobs)
            std::printf("  bed   %-16s %-20s ~%.3g particle-steps\n", fs::path(jobs[k].dir).filename().c_str(),
                        state.c_str(), jobs[k].cost_estimate);
        else {
            const PlannedPoint& p = plan.points[k - bed_jobs];
            const DrumSpec& d = p.scene.drum;
            std::printf("  point %-16s %-20s ~%.0f grains, %.3g s simulated, ~%.3g particle-steps, %s, %s  %s\n",
                        p.key.c_str(), state.c_str(), p.particles_estimate, p.simulated_s, p.cost_estimate,
                        p.scene.preset.c_str(),
                        d.periodic_axis ? "periodic slab"
                        : d.mirror_axis ? "half drum"
                                        : "whole drum",
                        p.label.c_str());
        }
    }
    for (const auto& r : rejected)
        std::printf("  cache rejected: %s (a run sets it aside as rejected_result.json and runs again)\n", r.c_str());
    const double total = plan_cost(pj, true), left = plan_cost(pj, false);
    std::printf(
        "estimated total: %.3g particle-steps, about %.2g core-hours at %.0e particle-steps/s per core (%.2g "
        "core-hours not in the cache)\n",
        total, total / kPlanningParticleStepsPerCoreSecond / 3600, kPlanningParticleStepsPerCoreSecond,
        left / kPlanningParticleStepsPerCoreSecond / 3600);
    std::vector<const RunJob*> all;
    for (const auto& j : jobs) all.push_back(&j);
    const std::string measured = measured_cost_line(measured_cost(all), left);
    if (!measured.empty()) std::printf("%s\n", measured.c_str());
    for (const auto& w : warnings) std::printf("warning: %s\n", w.c_str());
}

PlanOutcomes run_plan(const PlanJobs& pj, const RunnerOptions& ro, const MpiWorld& world) {
    const auto& jobs = pj.jobs;
    const std::size_t bed_jobs = pj.bed_jobs;
    std::vector<JobOutcome> outcomes(jobs.size());
    std::vector<bool> mine(jobs.size(), world.size == 1);
    int stop_signal = 0;
    if (world.size == 1) {
        outcomes = run_jobs(jobs, ro, stop_signal);
    } else {
        // Beds, a barrier (points need beds another rank may settle; the cache lies on a file
        // system every rank sees), then points.
        std::vector<double> bed_cost, point_cost;
        for (std::size_t k = 0; k < jobs.size(); ++k)
            (k < bed_jobs ? bed_cost : point_cost).push_back(jobs[k].cost_estimate);
        const auto bed_owner = deal(bed_cost, world.size), point_owner = deal(point_cost, world.size);
        std::vector<RunJob> my_beds, my_points;
        std::vector<std::size_t> bed_index, point_index;
        // A bed's rank sees none of its points, so whether it is still needed is decided here.
        const std::vector<JobOutcome> on_disk = outcomes_on_disk(jobs, ro.retry_failed);
        for (std::size_t k = 0; k < bed_jobs; ++k) {
            if (bed_owner[k] != world.rank) continue;
            mine[k] = true;
            if (on_disk[k].status == JobOutcome::not_needed)
                outcomes[k] = on_disk[k];
            else
                my_beds.push_back(jobs[k]), bed_index.push_back(k);
        }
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

    // Gather every rank's outcomes (and its results, so no shared file system is needed for
    // them), and hand the whole to every rank.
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
        mine_json["jobs"].push_back({{"index", k},
                                     {"status", status_name(outcomes[k].status)},
                                     {"wall_s", outcomes[k].wall_s},
                                     {"message", outcomes[k].message},
                                     {"result", result}});
    }
    nlohmann::json all = nlohmann::json::array();
    for (const auto& text : mpi_gather(world, mine_json.dump())) all.push_back(nlohmann::json::parse(text));
    if (world.size > 1) all = nlohmann::json::parse(mpi_broadcast_text(world, all.dump()));

    PlanOutcomes out;
    out.points.resize(jobs.size() - bed_jobs);
    out.beds.resize(bed_jobs);
    for (const auto& j : all) {
        out.signal = std::max(out.signal, j["signal"].get<int>());
        for (const auto& e : j["jobs"]) {
            const std::size_t k = e["index"].get<std::size_t>();
            const auto status = status_of(e["status"].get<std::string>());
            PointOutcome po;
            po.ok = status == JobOutcome::ran || status == JobOutcome::cached || status == JobOutcome::not_needed;
            po.cached = status == JobOutcome::cached;
            po.not_needed = status == JobOutcome::not_needed;
            po.message = status == JobOutcome::failed ? e["message"].get<std::string>() : status_name(status);
            po.dir = jobs[k].dir;
            po.result = read_run_result(e["result"]);
            po.wall_s = po.result.present ? result_wall_s(po.result) : e["wall_s"].get<double>();
            if (status == JobOutcome::interrupted || status == JobOutcome::not_run) ++out.unfinished;
            (k < bed_jobs ? out.beds[k] : out.points[k - bed_jobs]) = std::move(po);
        }
    }
    return out;
}

namespace {

// The first place where two JSON documents differ at all (numbers bit for bit), or "".
// Keys only the re-run has are a later build's added measurements (say a new observable):
// they are listed in added and are not a difference, since everything the earlier build
// wrote must still be identical.
std::string exact_difference(const nlohmann::json& a, const nlohmann::json& b, const std::string& path,
                             std::vector<std::string>& added) {
    if (a.type() != b.type()) return path + ": " + a.dump().substr(0, 60) + " vs " + b.dump().substr(0, 60);
    if (a.is_object()) {
        for (auto it = a.begin(); it != a.end(); ++it) {
            if (!b.contains(it.key())) return path + "/" + it.key() + ": absent from the re-run";
            const std::string d = exact_difference(*it, b[it.key()], path + "/" + it.key(), added);
            if (!d.empty()) return d;
        }
        for (auto it = b.begin(); it != b.end(); ++it)
            if (!a.contains(it.key())) added.push_back(path + "/" + it.key());
        return "";
    }
    if (a.is_array()) {
        if (a.size() != b.size())
            return path + ": " + std::to_string(a.size()) + " vs " + std::to_string(b.size()) + " entries";
        for (std::size_t k = 0; k < a.size(); ++k) {
            const std::string d = exact_difference(a[k], b[k], path + "/" + std::to_string(k), added);
            if (!d.empty()) return d;
        }
        return "";
    }
    return a == b ? "" : path + ": " + a.dump() + " vs " + b.dump();
}

std::string file_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

const RunJob* cheapest_cached_point(const PlanJobs& pj) {
    const RunJob* pick = nullptr;
    for (std::size_t k = pj.bed_jobs; k < pj.jobs.size(); ++k)
        if (outcome_on_disk(pj.jobs[k], false).status == JobOutcome::cached &&
            (!pick || pj.jobs[k].cost_estimate < pick->cost_estimate))
            pick = &pj.jobs[k];
    return pick;
}

std::string verify_dir(const RunJob& job, const std::string& cache_dir, const std::string& adopted,
                       const std::string& own) {
    return cache_dir + "/verify/" + adopted + "-by-" + own + "/" + fs::path(job.dir).filename().string();
}

const RunJob* adoption_point(const PlanJobs& pj, const std::string& cache_dir, const std::string& adopted,
                             const std::string& own) {
    for (std::size_t k = pj.bed_jobs; k < pj.jobs.size(); ++k) {
        RunJob kept = pj.jobs[k];
        kept.dir = verify_dir(pj.jobs[k], cache_dir, adopted, own);
        if (outcome_on_disk(pj.jobs[k], false).status == JobOutcome::cached &&
            outcome_on_disk(kept, false).status == JobOutcome::cached)
            return &pj.jobs[k];
    }
    return cheapest_cached_point(pj);
}

AdoptionCheck verify_adoption(const PlanJobs& pj, const std::string& cache_dir, const std::string& adopted,
                              const std::string& own, const RunnerOptions& runner, int& stop_signal) {
    AdoptionCheck check;
    const RunJob* cheapest = adoption_point(pj, cache_dir, adopted, own);
    if (!cheapest) {
        check.message = "no point of this plan is in the cache " + cache_dir + " under results revision " + adopted +
                        ": nothing to verify this build (results revision " + own + ") against";
        return check;
    }
    RunJob job = *cheapest;
    const std::string original = job.dir;
    job.dir = verify_dir(*cheapest, cache_dir, adopted, own);
    job.depends = -1;
    check.point_label = job.label;
    const bool rerun = outcome_on_disk(job, false).status != JobOutcome::cached;
    if (rerun) {
        std::error_code ec;
        fs::create_directories(job.dir, ec);
        const std::vector<JobOutcome> ran = run_jobs({job}, runner, stop_signal);
        if (stop_signal) {
            check.message = "stopped while re-running " + job.label;
            return check;
        }
        if (ran.empty() || ran[0].status == JobOutcome::failed || ran[0].status == JobOutcome::not_run) {
            check.message = "the re-run of " + job.label + " in " + job.dir + " did not finish" +
                            (ran.empty() || ran[0].message.empty() ? std::string() : ": " + ran[0].message);
            return check;
        }
    }
    nlohmann::json a = read_json_file(original + "/result.json"), b = read_json_file(job.dir + "/result.json");
    // Not physics: the machine's cost, the build's provenance (and the run's id and checksum), where the settled bed lay (a
    // cache that moved, say a committed one, names it elsewhere, and so does the scene hash),
    // and the scene's name (a point two sets share is named after the set that ran it first;
    // the cache key leaves the name out too). The rest of the scene is compared.
    for (const char* k : {"cost", "git_revision", "repose_version", "scene_hash", "run_id", "checksum"})
        a.erase(k), b.erase(k);
    for (nlohmann::json* r : {&a, &b})
        if (r->contains("scene")) {
            (*r)["scene"].erase("name");
            if ((*r)["scene"].contains("fill")) (*r)["scene"]["fill"].erase("from_bed");
        }
    std::vector<std::string> added;
    std::string d = exact_difference(a, b, "", added);
    if (d.empty() && fs::exists(original + "/theta_profile.csv") &&
        file_text(original + "/theta_profile.csv") != file_text(job.dir + "/theta_profile.csv"))
        d = "theta_profile.csv differs";
    if (!d.empty()) {
        check.message = "this build's re-run of " + job.label + " (" + job.dir + ") differs from the run of revision " +
                        adopted + " (" + original + "): " + d +
                        ": not the same physics, so its runs cannot be continued by this build";
        return check;
    }
    check.ok = true;
    check.message =
        (rerun ? "re-ran " + job.label + " with this build (results revision " + own + ") into " + job.dir
               : "compared this build's earlier re-run of " + job.label + " (results revision " + own + ", " + job.dir +
                     ") again") +
        ": result.json (outside cost and provenance) and theta_profile.csv identical to the run of revision " + adopted;
    if (!added.empty()) {
        std::string keys;
        for (const auto& k : added) keys += (keys.empty() ? "" : ", ") + k;
        check.message += "; this build also writes " + keys +
                         ", which the adopted runs lack (measured by a later build; the rest is the same)";
    }
    return check;
}

}  // namespace repose

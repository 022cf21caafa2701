// A plan's runs: its beds and points as jobs in a cache directory, run by this process or
// dealt over MPI ranks, and their outcomes (with each point's result.json) on every rank.
// `repose figures` and `repose calibrate` both run their points through here, so that both
// get the same cache, resume, jobs and ranks.
#pragma once
#include <string>
#include <vector>

#include "study/point_outcome.hpp"
#include "study/mpi_world.hpp"
#include "study/point_plan.hpp"
#include "study/point_runner.hpp"
#include "results/run_result.hpp"

namespace repose {

// What a session over a cache takes from its command line, for `repose figures` and
// `repose calibrate` alike.
struct CachedSessionOptions {
    std::string path;  // the figure-set or calibration JSON
    std::string out_dir;
    std::string cache_dir;  // default OUT/cache
    int jobs = 0;           // runs at once per rank; 0: the CPUs this process may use
    double checkpoint_every_minutes = 2;
    double progress_every_minutes = 1;  // the running points' progress and the total ETA; 0: off
    bool retry_failed = false;
    bool dry_run = false;
    bool quiet = false;
    std::string adopt_revision;  // continue another build's runs under its revision, once verify_adoption
                                 // shows this build gives the same bits (below)
    std::string program;         // the repose executable each run starts; "": this process's own
};

struct PlanJobs {
    std::vector<RunJob> jobs;  // the beds first (they unblock points), then the points
    std::size_t bed_jobs = 0;
};

// CACHE/beds/KEY and CACHE/points/KEY; a point that shares a bed starts from its settled_bed.vtp.
PlanJobs plan_jobs(const Plan& plan, const std::string& cache_dir);

// Particle-steps the jobs not yet in the cache would take (all of them with `all`; a bed not
// needed counts as done).
double plan_cost(const PlanJobs& jobs, bool all);
// The planner's cost model: the pace of one core of this project's machine (AMD EPYC, the
// AVX-512 force kernel), measured 2.0e7 at a million grains and 2.2e7 at 29,000 by repose
// bench and 2.0-2.8e7 by the runs of the paper calibration (2,822-grain slabs): the low end,
// so that a plan is not optimistic. docs/performance.md has the measurements.
constexpr double kPlanningParticleStepsPerCoreSecond = 2e7;

// The dry run's listing: every job, what the cache holds of it, the estimated total.
void print_plan(const Plan& plan, const PlanJobs& jobs, const std::vector<std::string>& warnings);

// How many of the jobs are not in the cache (a finished result.json), not counting a settled
// bed whose points are all done (outcomes_on_disk: not needed).
std::size_t jobs_missing(const PlanJobs& jobs);
// Per job: in the cache, or a bed not needed.
std::vector<bool> jobs_done(const PlanJobs& jobs);

struct PlanOutcomes {
    std::vector<PointOutcome> points, beds;
    int signal = 0;              // SIGINT/SIGTERM stopped the session
    std::size_t unfinished = 0;  // jobs interrupted or not run
};

// Runs what the cache lacks and returns every job's outcome, on every rank.
PlanOutcomes run_plan(const PlanJobs& jobs, const RunnerOptions& options, const MpiWorld& world);
// Every job's outcome as the cache holds it now, running nothing (`repose figures --so-far`):
// finished runs with their result.json, failed ones as failed, and the rest pending, with
// how far each is ("checkpoint: measure 12 % (2.2 of 18 s)", "not run yet"); `unfinished`
// counts the pending jobs.
PlanOutcomes outcomes_so_far(const Plan& plan, const PlanJobs& jobs);

// Wall seconds a result's own cost record says its run took (all phases).
double result_wall_s(const RunResult& result);

// What the finished runs among `jobs` cost by their own records: core-seconds and
// particle-steps (grains times steps). A run's core-seconds are its process's CPU seconds,
// summed over every phase and every session that worked on it, where its record has them all;
// otherwise (a result written before they were counted, or resumed from such a checkpoint)
// the wall seconds of every phase times the run's threads, which also counts the time it
// waited for a core.
struct MeasuredCost {
    std::size_t runs = 0, runs_by_wall = 0;  // runs_by_wall: of `runs`, those counted by wall time
    double core_seconds = 0, particle_steps = 0;
};
// A result's core-seconds as measured_cost counts them (NaN when its record has neither).
double result_core_s(const RunResult& result);
MeasuredCost measured_cost(const std::vector<const RunJob*>& jobs);
// The dry run's line for it, with what `left_particle_steps` would take at that pace; "" when
// no run is finished.
std::string measured_cost_line(const MeasuredCost& cost, double left_particle_steps);

// --adopt-revision: before a build adds runs to a cache keyed by another build's results
// revision, it re-runs the cheapest finished point of the plan into
// CACHE/verify/ADOPTED-by-OWN/KEY and requires the same result.json (outside cost and
// provenance) and the same theta_profile.csv, bit for bit: the same physics, shown, not
// assumed. A verification done before is compared again, not re-run. Root only.
struct AdoptionCheck {
    bool ok = false;
    std::string message;      // what was compared, or why adoption is refused
    std::string point_label;  // the point re-run
};
// The plan's cheapest point whose run is in the cache, or null.
const RunJob* cheapest_cached_point(const PlanJobs& jobs);
// CACHE/verify/ADOPTED-by-OWN/KEY: where verify_adoption re-runs `job`.
std::string verify_dir(const RunJob& job, const std::string& cache_dir, const std::string& adopted_revision,
                       const std::string& own_revision);
// The point verify_adoption checks: one this build has re-run before (compared again, not
// re-run: the cheapest cached point moves as cheaper points finish), else the cheapest, or null.
const RunJob* adoption_point(const PlanJobs& jobs, const std::string& cache_dir, const std::string& adopted_revision,
                             const std::string& own_revision);
AdoptionCheck verify_adoption(const PlanJobs& jobs, const std::string& cache_dir, const std::string& adopted_revision,
                              const std::string& own_revision, const RunnerOptions& runner, int& stop_signal);

}  // namespace repose

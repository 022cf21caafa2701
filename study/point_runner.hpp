// Runs a figure set's jobs (settled beds and points), each as a `repose run` child process
// in its own cache directory, several at once. A directory with result.json is done and is
// never run again; one with a checkpoint resumes from it; one with failed.json failed
// before (not retried unless asked). Children get SIGTERM when this process dies, so they
// leave a checkpoint; SIGINT/SIGTERM to this process stops them the same way.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace repose {

struct RunJob {
    std::string dir;          // the cache directory of this run
    nlohmann::json document;  // its scene
    std::string label;        // for progress lines
    double cost_estimate = 0;
    int depends = -1;        // index of a job that must succeed first (its settled bed)
    std::string needs_file;  // a file that must exist before it starts (a bed made elsewhere)
    int priority = 0;        // higher starts first (a campaign's earlier sets), then beds, then the costliest
    // The file its dependents start from (a bed's settled_bed.vtp): without it the job is not
    // done for them, though its result.json stands as the record of what it cost.
    std::string product;
};

struct JobOutcome {
    // not_needed: a settled bed that no unfinished point starts from (outcomes_on_disk).
    enum Status { cached, ran, failed, interrupted, not_run, not_needed } status = not_run;
    double wall_s = 0;    // this session's wall time for the run
    std::string message;  // why it failed
    // Its result.json passes the cache check, but its product is gone (a kept study's bed,
    // not committed): the result still counts as the record of its cost.
    bool cost_recorded = false;
};

struct RunnerOptions {
    std::string program;  // the repose executable
    int jobs = 1;         // runs at once
    double checkpoint_every_minutes = 2;
    double progress_every_minutes = 1;  // the running runs' progress and the session's ETA this often; 0: off
    bool retry_failed = false;
    bool quiet = false;
    std::string prefix;                      // for progress lines (the MPI rank)
    std::string command = "repose figures";  // progress lines begin with it
};

// Returns one outcome per job; `interrupted` is set when a signal stopped the session.
std::vector<JobOutcome> run_jobs(const std::vector<RunJob>& jobs, const RunnerOptions& options, int& stop_signal);

// How many runs this process should keep going at once: the CPUs it may use, shared with
// the other ranks on the node when it is not bound to a subset.
int default_jobs(int local_ranks);

// The outcome of a finished earlier run of `job`, from the files in its directory: cached
// (a result.json that passes cached_result_problem, and its product, if it has one, beside
// it), failed, or not_run. A result.json that
// does not pass is not_run, with the reason in `message`; run_jobs sets it aside
// (rejected_result.json) before running the job again.
JobOutcome outcome_on_disk(const RunJob& job, bool retry_failed);

// Every job's outcome_on_disk, except that a job other jobs depend on (a settled bed) whose
// dependents are all cached is not_needed rather than not_run: a bed is only a means to its
// points, so a cache whose points are done is complete without it (a new checkout of a study
// that keeps its largest beds out of git does not settle them again). A job list holding a
// bed without its points (an MPI rank's share) cannot tell, and runs it.
std::vector<JobOutcome> outcomes_on_disk(const std::vector<RunJob>& jobs, bool retry_failed);

}  // namespace repose

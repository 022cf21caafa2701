// A calibration from its file to its result: the search proposes parameter vectors, each
// becomes one point per condition group (a scene) in a figure-set plan, the plan runs
// through the figure-set machinery (cache by resolved scene, shared settled beds, jobs,
// MPI ranks, checkpoints), and the points' result.json values go back to the search.
// A resumed calibration replays its finished evaluations from the cache: the search is a
// function of what it was told, so it proposes the same points and nothing runs twice.
#pragma once
#include <string>
#include <vector>

#include "calibration/calibration_spec.hpp"
#include "calibration/response_surface_search.hpp"
#include "study/mpi_world.hpp"
#include "study/plan_runs.hpp"
#include "study/point_runner.hpp"

namespace repose {

struct CalibrationSessionOptions {
    std::string cache_dir;
    RunnerOptions runner;
    std::string revision;      // the results revision in every key
    std::string own_revision;  // this build's: another `revision` is adopted only after verify_adoption
    bool dry_run = false;      // replay what the cache holds, print the next batch's plan, run nothing
};

// What one evaluation ran: a point per condition group.
struct EvaluationRecord {
    std::vector<std::string> point_keys, point_dirs, status;  // per group
    std::vector<std::string> models;                          // per group: "periodic slab", "half drum", "whole drum"
    // per group: the run's regime where its angle is not a dynamic angle of repose
    // ("ill-defined", "centrifugal", "slipping"), else "": the search used it all the same
    std::vector<std::string> not_dynamic;
    double core_s = 0;  // the runs' own wall seconds (one thread each), beds it settled included
    double estimated_particle_steps = 0;
    std::size_t from_cache = 0;
};

struct CalibrationOutcome {
    std::vector<EvaluationRecord> records;       // one per evaluation in the search's history
    int signal = 0;                              // stopped by SIGINT/SIGTERM
    std::size_t unfinished = 0;                  // runs left unfinished (then no result)
    bool dry_run_stopped = false;                // the dry run reached a batch the cache lacks
    double estimated_core_s_next = 0;            // the dry run: that batch's estimate (what the cache lacks of it)
    double estimated_core_s_per_evaluation = 0;  // the dry run: that batch's estimate per evaluation, cached or not
    std::size_t next_batch_size = 0;
    std::string adoption;  // --adopt-revision: what the verifying re-run showed
    bool adoption_refused = false;
};

CalibrationOutcome run_calibration(const CalibrationSpec& spec, ResponseSurfaceSearch& search,
                                   const CalibrationSessionOptions& options, const MpiWorld& world);

// `repose calibrate` as library code: a calibration file to its outputs in OUT
// (calibrated_scene.json, calibration.json, report.md/html), through the search, the runs
// and the report; messages go to stderr as the command's do.
using CalibrationFileOptions = CachedSessionOptions;

// 0 converged or screened; 1 an I/O error or unfinished runs; 2 a bad file; 3 the budget
// spent; 4 failed; 5 not verified; 128 + N stopped by signal N (the same call continues).
int run_calibration_file(const CalibrationFileOptions& options, const MpiWorld& world);

}  // namespace repose

// A calibration from its file to its result: the search proposes parameter vectors, each
// becomes one point per condition group (a scene) in a figure-set plan, the plan runs
// through the figure-set machinery (cache by resolved scene, shared settled beds, jobs,
// MPI ranks, checkpoints), and the points' result.json values go back to the search.
// A resumed calibration replays its finished evaluations from the cache: the search is a
// function of what it was told, so it proposes the same points and nothing runs twice.
#pragma once
#include <string>
#include <vector>

#include "calibration/calibration_outcome.hpp"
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

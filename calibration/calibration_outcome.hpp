// What a calibration ran and how it ended, evaluation by evaluation: what the session
// (calibration_session) fills and the report (calibration_report) reads.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace repose {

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

}  // namespace repose

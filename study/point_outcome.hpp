// One job of a plan (a point or a settled bed) as the figures, the report and a calibration
// see it: how it ended, and its result.json read once into the typed RunResult.
#pragma once
#include <string>

#include "results/run_result.hpp"

namespace repose {

struct PointOutcome {
    bool ok = false;
    bool cached = false;      // the result was in the cache before this session
    bool pending = false;     // not finished yet (a report --so-far): not drawn, not failed
    bool not_needed = false;  // a settled bed whose points were all done: not settled (again)
    std::string message;      // why it failed; how far a pending run is
    double wall_s = 0;        // wall seconds of the run that made the result
    RunResult result;         // the run's result.json (present false when it failed or for a bed)
    std::string dir;          // where the run lies (its renders, its log)
};

}  // namespace repose

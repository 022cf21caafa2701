// `repose figures` as library code: a figure set from its file to its report, through the
// plan, the runs (cache, jobs, MPI ranks, checkpoints, resume), the figures and the report.
// Its messages go to stderr as the command's do; the result is the command's exit status.
#pragma once
#include <string>
#include <vector>

#include "study/mpi_world.hpp"
#include "study/plan_runs.hpp"

namespace repose {

struct FigureSetSessionOptions : CachedSessionOptions {
    std::vector<std::string> overrides;  // "key.path=JSON value" for every point (after the set's own "set")
    std::string results_revision;        // draw from another build's runs (its results revision); runs nothing
    // Draw the report from the runs finished so far, into OUT/so_far: runs nothing, checks nothing;
    // the points not finished are listed (how far each is) and left out of figures and fits.
    bool so_far = false;
    // The PNG figures' resolution: the set's chart size (default 960 x 640 px) is 6.4 x 4.27
    // inches at 150 dpi; 300 doubles their pixels and text size (print), 0 keeps it.
    double png_dpi = 0;
    // Set by run_figure_sets for each set of a campaign under --adopt-revision: the adoption was
    // verified once over all the sets (the message says how), so the set does not verify again
    // (a set with no cached point of its own may then add runs under the adopted revision).
    std::string adoption_verified;
};

// 0 done; 1 an I/O error, runs missing for --results-revision, or an adoption refused; 2 a bad set; 4 points
// failed or a figure has no data; 128 + N stopped by signal N (the same call continues).
int run_figure_set(const FigureSetSessionOptions& options, const MpiWorld& world);

// Several figure sets in one call (a campaign): their runs first, as one pool (each run once,
// however many sets share it; set by set in the order given, a core a set cannot use taking
// the next set's runs), then each set's figures and report, to OUT/<its file's stem>, all
// sharing one cache (default OUT/cache). Stopped by a signal, it still writes the reports of
// the sets whose runs are all done. The dry
// run prints each set's plan and then their total, every run counted once. Under
// --adopt-revision the campaign re-runs the cheapest cached point of all the sets once, before
// the first set runs (a set without a cached point of its own is covered by it). One path is
// run_figure_set itself (its report in OUT). Stops at the first set stopped by a signal; else
// the first non-zero status of the sets (after running them all).
int run_figure_sets(const std::vector<std::string>& paths, const FigureSetSessionOptions& options,
                    const MpiWorld& world);

}  // namespace repose

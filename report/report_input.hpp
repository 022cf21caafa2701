// What a figure set's report is made of: the set, its plan, every job's outcome, the figures'
// numbers and files, the shortcuts' and repeats' measurements, and how the session ran; and
// the few numbers several writers derive from it (report_writer, measured_presets).
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "figures/figure_data.hpp"
#include "figures/figure_set.hpp"
#include "figures/repeat_scatter.hpp"
#include "figures/shortcut_bias.hpp"
#include "study/point_plan.hpp"

namespace repose {

struct FigureFiles {
    std::vector<std::string> charts;  // relative to DIR: figures/ID.png, figures/ID.svg, figures/ID.pdf
    std::vector<std::pair<std::string, std::string>> images;  // (caption, figures/...png)
};

struct ReportInput {
    const FigureSet* set = nullptr;
    const Plan* plan = nullptr;
    std::vector<PointOutcome> points;
    std::vector<PointOutcome> beds;
    std::vector<FigureData> figures;
    std::vector<FigureFiles> files;
    std::vector<std::string> warnings;
    double session_wall_s = 0;
    int ranks = 1, jobs = 1;
    std::string cache_dir;
    std::string results_revision;         // of the build whose runs these are (empty: this build's)
    bool so_far = false;                  // drawn from the runs finished so far (others pending)
    std::vector<ShortcutBias> shortcuts;  // the set's shortcuts and their measured bias
    std::vector<RepeatScatter> repeats;   // the set's repeats: seeds of one scene and their scatter
};

// How many points have not finished (a report --so-far).
std::size_t pending_points(const ReportInput& in);

// The results revision the report's runs were made by.
std::string results_revision_of(const ReportInput& in);
// The mean wall seconds of a sweep's runs (its seeds); NAN when the plan has none in it.
double sweep_mean_wall_s(const ReportInput& in, const std::string& sweep);

}  // namespace repose

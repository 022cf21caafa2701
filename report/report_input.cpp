#include "report_input.hpp"

#include <algorithm>
#include <cmath>

#include "version.hpp"

namespace repose {

std::size_t pending_points(const ReportInput& in) {
    std::size_t n = 0;
    for (const auto& p : in.points) n += p.pending;
    return n;
}

std::string results_revision_of(const ReportInput& in) {
    return in.results_revision.empty() ? std::string(REPOSE_RESULTS_REVISION) : in.results_revision;
}

double sweep_mean_wall_s(const ReportInput& in, const std::string& sweep) {
    double wall = 0;
    int runs = 0;
    for (std::size_t i = 0; i < in.plan->points.size() && i < in.points.size(); ++i) {
        const auto& sw = in.plan->points[i].sweeps;
        if (std::find(sw.begin(), sw.end(), sweep) == sw.end()) continue;
        wall += in.points[i].wall_s;
        ++runs;
    }
    return runs ? wall / runs : NAN;
}

}  // namespace repose

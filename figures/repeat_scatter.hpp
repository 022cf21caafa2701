// Repeats: the same scene run under several seeds, and whether the runs' own error bars hold.
// Each run's error bar (the angle meter's block error of its time series) is an estimate; the
// seeds are independent samples of the same physics, so their scatter about their mean tests
// it. Every comparison in a report (against the paper, a shortcut's bias) uses those bars.
//
//   weighted mean  m = sum(v_i / e_i^2) / sum(1 / e_i^2),  its error 1 / sqrt(sum(1 / e_i^2))
//   chi^2 / (n - 1) = sum((v_i - m)^2 / e_i^2) / (n - 1)
//
// near 1 (within about sqrt(2 / (n - 1))) when the bars are right, well above it when they are
// too small; s / e_rms compares the seeds' sample standard deviation with the rms error bar.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "study/point_outcome.hpp"
#include "figures/figure_set.hpp"
#include "study/point_plan.hpp"

namespace repose {

// Refuses (ConfigError naming repeats[k]) a repeat with fewer than 2 points, or whose points
// differ in anything but their seed (they would not be repeats), or cannot measure its quantity.
void check_repeats(const FigureSet& set, const Plan& plan);

struct RepeatScatter {
    std::string name, quantity, unit;  // unit: "deg", or "cm" for zeta
    struct Run {
        std::string label;
        double value = NAN, err = NAN;
        std::string state;  // "measured", or why not
    };
    std::vector<Run> runs;
    std::size_t measured = 0;  // runs with a value and an error bar
    double weighted_mean = NAN, weighted_err = NAN;
    double sample_sd = NAN, rms_err = NAN, chi2_per_dof = NAN;
    std::string state;  // "measured" (2 or more runs), or why not
};

std::vector<RepeatScatter> repeat_scatters(const FigureSet& set, const Plan& plan,
                                           const std::vector<PointOutcome>& outcomes);

nlohmann::json repeat_json(const RepeatScatter& r);

}  // namespace repose

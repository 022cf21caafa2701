// The inverse-variance mean of independent measurements, and their scatter about it: what a
// shortcut measured pair by pair ("match") and a repeat (seeds of one scene) both report.
//
//   mean = sum(v_i / e_i^2) / sum(1 / e_i^2),  err = 1 / sqrt(sum(1 / e_i^2)),
//   chi^2 / (n - 1) = sum(((v_i - mean) / e_i)^2) / (n - 1)   (NaN for n < 2)
#pragma once
#include <cmath>
#include <vector>

#include "results/run_result.hpp"

namespace repose {

struct WeightedMean {
    double mean = NAN, err = NAN, chi2_per_dof = NAN;
};

// Every error must be finite and positive (the callers keep only such measurements).
inline WeightedMean inverse_variance_mean(const std::vector<ResultEstimate>& xs) {
    WeightedMean m;
    if (xs.empty()) return m;
    double sw = 0, swv = 0;
    for (const auto& x : xs) sw += 1 / (x.err * x.err), swv += x.value / (x.err * x.err);
    m.mean = swv / sw, m.err = 1 / std::sqrt(sw);
    if (xs.size() < 2) return m;
    double chi2 = 0;
    for (const auto& x : xs) chi2 += std::pow((x.value - m.mean) / x.err, 2);
    m.chi2_per_dof = chi2 / double(xs.size() - 1);
    return m;
}

}  // namespace repose

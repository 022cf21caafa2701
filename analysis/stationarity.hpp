// When a measured series has become stationary: the transient's rule of an accuracy-driven
// run length (phases.length "accuracy"; analysis/run_length.hpp holds both rules).
#pragma once
#include <cstddef>
#include <vector>

namespace repose {

// The MSER truncation rule (White 1997; White, Cobb and Spratt 2000): the number d of leading
// samples to discard is the one that minimises the marginal standard error of the rest,
//   MSER(d) = sum_{i >= d} (x_i - mean_d)^2 / (n - d)^2,
// searched over d <= n/2 (the rest keeps at least half the series: MSER's known end effect,
// a few last samples of small spread, stays out of the search). A minimum at the search's end
// means the statistic still falls there, so the series is still drifting (or too short):
// `stationary` is then false.
struct Truncation {
    bool stationary = false;
    std::size_t discard = 0;  // samples before the truncation point
    std::size_t samples = 0;  // the series' length
};
Truncation mser_truncation(const std::vector<double>& series);

// Fewest samples either rule decides on: blocking needs several levels, and MSER a series
// whose halves both hold a handful of samples.
inline constexpr std::size_t kLeastSamplesToStop = 16;

}  // namespace repose

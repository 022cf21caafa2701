#include "stationarity.hpp"

#include <cmath>
#include <limits>

namespace repose {

Truncation mser_truncation(const std::vector<double>& x) {
    Truncation t;
    t.samples = x.size();
    const std::size_t n = x.size();
    if (n < 6) return t;
    // Suffix sums of x and x^2 give each candidate's statistic in O(1); the sums are taken
    // about the series' first value so that the difference of squares keeps its digits.
    const std::size_t last = n / 2;  // the search's end: the rest keeps at least half the series
    const double origin = x.front();
    double sum = 0, sum2 = 0, best = std::numeric_limits<double>::infinity();
    std::size_t best_d = last;
    for (std::size_t k = n; k-- > 0;) {
        const double v = x[k] - origin;
        sum += v, sum2 += v * v;
        if (k > last) continue;
        const double m = double(n - k);
        const double stat = std::max(0.0, sum2 - sum * sum / m) / (m * m);
        if (stat <= best) best = stat, best_d = k;  // ties go to the earlier truncation
    }
    t.discard = best_d;
    // A minimum at the search's end says the statistic still falls there: the series drifts.
    t.stationary = best_d + 1 < last;
    return t;
}

}  // namespace repose

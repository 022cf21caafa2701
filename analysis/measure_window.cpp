#include "analysis/measure_window.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace repose {

std::vector<std::size_t> window_snapshots(const std::vector<double>& times_s, double period_s,
                                          const RevolutionWindow& w) {
    std::vector<std::size_t> kept;
    if (times_s.empty()) return kept;
    if (w.whole()) {
        for (std::size_t i = 0; i < times_s.size(); ++i) kept.push_back(i);
        return kept;
    }
    if (!(period_s > 0) || !std::isfinite(period_s))
        throw std::invalid_argument("a window in revolutions needs a turning drum (the snapshots say omega = 0)");
    double gap = INFINITY;
    for (std::size_t i = 1; i < times_s.size(); ++i) gap = std::min(gap, times_s[i] - times_s[i - 1]);
    const double tol = std::isfinite(gap) && gap > 0 ? 0.25 * gap : 1e-9 * period_s;
    const double open = times_s.front() + w.skip_rev * period_s - tol;
    const double close = w.length_rev > 0 ? times_s.front() + (w.skip_rev + w.length_rev) * period_s + tol : INFINITY;
    for (std::size_t i = 0; i < times_s.size(); ++i)
        if (times_s[i] >= open && times_s[i] <= close) kept.push_back(i);
    if (kept.empty() || (w.length_rev > 0 && times_s.back() < close - 2 * tol)) {
        char buf[300];
        std::snprintf(
            buf, sizeof buf,
            "the window of %g revolutions after skipping %g does not fit the snapshots, which span %.4g revolutions "
            "(%zu snapshots)",
            w.length_rev, w.skip_rev, (times_s.back() - times_s.front()) / period_s, times_s.size());
        throw std::invalid_argument(buf);
    }
    return kept;
}

}  // namespace repose

// Which of a run's snapshots a window of revolutions takes, so that one long run also
// measures the shorter averaging windows and longer transients a user might pick instead:
// a window that starts where the run's measurement started is what a run measuring that
// long would have seen (the same trajectory, snapshot for snapshot); one that starts later
// stands for a longer transient.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace repose {

struct RevolutionWindow {
    double skip_rev = 0;    // revolutions after the first snapshot before the window opens
    double length_rev = 0;  // revolutions the window spans; 0: to the last snapshot
    bool whole() const { return skip_rev == 0 && length_rev == 0; }
};

// times_s: the snapshots' times, increasing; period_s: one revolution. A snapshot within a
// quarter of the snapshot interval of either edge is inside (the times are sums of steps).
// Returns the indices the window keeps; throws std::invalid_argument, saying why, when the
// drum does not turn or the window keeps no snapshot.
std::vector<std::size_t> window_snapshots(const std::vector<double>& times_s, double period_s,
                                          const RevolutionWindow& window);

}  // namespace repose

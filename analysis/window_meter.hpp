// A measurement window inside a run: an angle meter that sees only the snapshots of a
// window of revolutions, and may read slices of another width. One long run then also
// measures what a shorter averaging window, a longer transient or another slice width
// would have given on the same trajectory (scene key analysis.windows), with no snapshots
// kept: the speed-accuracy study's reference run measures its windows this way. Its
// results have the shape of `repose measure --skip-rev --window-rev` on saved snapshots.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/angle_meter.hpp"
#include "analysis/measure_window.hpp"

namespace repose {

class WindowMeter : public SnapshotObserver {
public:
    // period_s: one revolution; interval_s: the snapshot interval (edges within a quarter
    // of it count as inside, as in window_snapshots()).
    WindowMeter(std::string name, RevolutionWindow window, AngleMeterSpec spec, double period_s, double interval_s);
    void on_snapshot(const Snapshot& snapshot) override;
    const std::string& name() const { return name_; }

    // The meter's results plus what the window was and what a run ending at its last
    // snapshot would have cost (steps counted from the filling).
    nlohmann::json results(std::size_t particles) const;
    nlohmann::json state() const;
    void restore(const nlohmann::json& state);  // throws std::runtime_error on a bad state

private:
    std::string name_;
    RevolutionWindow window_;
    AngleMeterSpec spec_;
    double period_s_, tolerance_s_;
    AngleMeter meter_;
    std::size_t seen_ = 0, kept_ = 0;
    double first_seen_s_ = 0, first_kept_s_ = 0, last_kept_s_ = 0;
    std::uint64_t last_kept_step_ = 0;
};

// The "window" and "analysis" blocks of a windowed measurement, shared with `repose measure`.
nlohmann::json window_json(const RevolutionWindow& w, std::size_t kept, std::size_t of, double first_s, double last_s);
nlohmann::json analysis_json(const AngleMeterSpec& spec);

}  // namespace repose

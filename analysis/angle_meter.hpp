// The angle meter: an observer of the snapshot stream (or of saved snapshots) that turns
// each snapshot into Theta per axial slice, and the series into time averages with block
// errors, the smoothed profile, the end-cap and middle angles, the profile fit, the regime,
// the mean surface shape of the end and middle slices, and the wall grains' speed against the
// wall's (analysis/wall_slip.hpp).
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/profile_fit.hpp"
#include "analysis/slice_angle.hpp"
#include "engine/snapshot.hpp"

namespace repose {

struct AngleMeterSpec {
    double slice_width_m = 0.005;  // axial
    SliceSpec slice;               // how each slice is read
    // Half a drum with the symmetry plane at z = L: one end cap (z = 0), the middle next to
    // the mirror, and the profile fitted over the whole drum's length 2L.
    bool mirror = false;
    // A periodic slab: no end caps, every slice is the middle. Otherwise the end-cap slices are
    // never counted in the middle, however few the slices (the scene refuses fewer than 3).
    bool periodic = false;
};

class AngleMeter : public SnapshotObserver {
public:
    explicit AngleMeter(AngleMeterSpec spec) : spec_(spec) {}
    void on_snapshot(const Snapshot& snapshot) override;
    std::size_t snapshots() const { return times_.size(); }
    double first_time_s() const { return times_.empty() ? 0.0 : times_.front(); }

    // Per snapshot, the mean angle of the middle slices (of the end-cap slices), as the
    // run-length rules read it (analysis/run_length.hpp); a slice's snapshots without a surface
    // are left out, as in the averages.
    std::vector<double> middle_series() const;
    std::vector<double> endcap_series() const;

    // Everything the meter found, as result.json's observables.
    nlohmann::json results() const;
    // results()'s profile as CSV: z_m, theta_deg, err_deg, theta_smoothed_deg,
    // err_smoothed_deg, theta_centroid_deg, err_centroid_deg, valid_fraction
    static std::string profile_csv(const nlohmann::json& results);

    // Everything the meter has gathered, so that a checkpoint carries it and a resumed run
    // needs no saved snapshots to replay; restore() into a meter of the same spec continues
    // exactly (the doubles round-trip bit for bit). Throws std::runtime_error on a bad state.
    nlohmann::json state() const;
    void restore(const nlohmann::json& state);
    static AngleMeter from_state(const nlohmann::json& state);  // a meter of the saved spec

private:
    bool in_middle(int slice, double z_m, double middle_z_m, double width_m) const;
    std::vector<double> mean_series(const std::vector<int>& slices) const;
    // Each slice's mean angle and centroid angle over the snapshots, and the points the
    // profile law is fitted to.
    struct SliceProfile {
        std::vector<double> z, theta, err, centroid, centroid_err, valid_fraction;
        std::vector<ProfilePoint> fit_points;
    };
    SliceProfile slice_profile(double width_m) const;
    nlohmann::json profile_json(const SliceProfile& p) const;
    nlohmann::json endcap_json() const;
    struct SliceSeries {
        std::vector<double> theta, theta_err, centroid, steeper;
        int valid = 0, s_shaped = 0, seen = 0;
        std::vector<double> surface_sum, surface_count;  // mean height per column bin
    };
    void ensure_slices(const Snapshot& s);
    AngleMeterSpec spec_;
    double length_m_ = 0, radius_m_ = 0;
    int slices_ = 0;
    std::vector<double> times_;
    std::vector<double> bed_centroid_over_r_;  // per snapshot: the whole bed's centroid, distance from the axis / R
    std::vector<double> wall_speed_ratio_;     // per snapshot; NaN where none was measured
    std::vector<SliceSeries> series_;
    std::vector<std::vector<std::uint32_t>> members_;  // per slice, reused for every snapshot
    double profile_bin_m_ = 0;
    int profile_bins_ = 0;
};

}  // namespace repose

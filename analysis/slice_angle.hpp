// The free-surface angle of one axial slice of the bed, two independent ways:
//  - surface line: in the cross-section, with "up" against gravity, the topmost grain
//    centre of each column (columns `column_width_m` wide across the drum) is a surface
//    point; a least-squares line through the points of the central `chord_fraction` of
//    the surface chord gives Theta = atan(slope);
//  - centroid: the bed's centroid lies on the perpendicular from the drum axis to a flat
//    surface, whatever the fill level, so its direction from "down" is Theta too.
// S-shaped surfaces: two lines are also fitted to the surface points of the central 90 %
// of the chord, split at the break point that minimises the squared residuals. The
// surface counts as S-shaped when the two slopes differ by more than
// `s_shape_threshold_deg` and the two lines leave less than half the single line's
// residual; the paper then took the steeper line (theta_steeper_deg).
// Angles are in degrees, positive when the surface rises in the direction the drum's
// bottom moves (Omega > 0 about +z moves the bottom towards +x).
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "engine/snapshot.hpp"

namespace repose {

struct SliceSpec {
    double column_width_m = 0;
    double chord_fraction = 0.6;
    double s_shape_threshold_deg = 5.0;
};

struct SliceAngle {
    double theta_deg = 0;           // surface-line estimate
    double theta_err_deg = 0;       // its standard error from the line fit's residuals
    double theta_centroid_deg = 0;  // centroid estimate
    int surface_points = 0;         // columns used by the line fit
    bool valid = false;             // enough surface points for a line (>= 5)
    double theta_lower_deg = 0, theta_upper_deg = 0, break_across_m = 0;  // two-line fit
    double theta_steeper_deg = 0;
    bool s_shaped = false;
    // The fitted line in (across, height): height = line_intercept_m + line_slope * across,
    // over the central chord [chord_lo_m, chord_hi_m] (for drawing it).
    double line_slope = 0, line_intercept_m = 0, chord_lo_m = 0, chord_hi_m = 0;
    std::vector<std::pair<double, double>> surface;  // (across, height) of every column's top grain
};

// The cross-section's axes: "up" against gravity, "side" the across direction (both in
// the x-y plane); across = dot(p, side), height = dot(p, up).
struct SliceFrame {
    Vec3 side, up;
};
SliceFrame slice_frame(const Snapshot& s);
// Why the snapshot's gravity defines no free surface to measure or draw (not finite, zero, or
// along the drum's axis), or "".
std::string gravity_problem(const Snapshot& s);

// The slice made of the grains `members` of `s`.
SliceAngle measure_slice(const Snapshot& s, const std::vector<std::uint32_t>& members, const SliceSpec& spec);
// The slice of the grains whose centres lie in [z_lo, z_hi).
SliceAngle measure_slice(const Snapshot& s, double z_lo, double z_hi, const SliceSpec& spec);

}  // namespace repose

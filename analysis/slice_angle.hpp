// The free-surface angle of one axial slice of the bed, two independent ways:
//  - surface line: in the cross-section, with "up" against gravity, the topmost grain
//    centre of each column (columns `column_width_m` wide across the drum) is a surface
//    point; a least-squares line through the points of the central `chord_fraction` of
//    the surface chord gives Theta = atan(slope);
//  - centroid: the bed's centroid lies on the perpendicular from the drum axis to a flat
//    surface, whatever the fill level, so its direction from "down" is Theta too.
// Angles are in degrees, positive when the surface rises in the direction the drum's
// bottom moves (Omega > 0 about +z moves the bottom towards +x).
#pragma once
#include <vector>

#include "engine/snapshot.hpp"

namespace repose {

struct SliceAngle {
    double theta_deg = 0;           // surface-line estimate
    double theta_centroid_deg = 0;  // centroid estimate
    int surface_points = 0;         // columns used by the line fit
    bool valid = false;             // enough surface points for a line (>= 5)
};

// Grains of `s` whose centres lie in [z_lo, z_hi).
SliceAngle measure_slice(const Snapshot& s, double z_lo, double z_hi, double column_width_m, double chord_fraction);

}  // namespace repose

// The free surface as a height field over (across, z): in each bin, the top of the highest
// grain (centre height + radius, "up" against gravity), smoothed over the 3x3 neighbours
// that hold grains, and the local slope angle across the drum, atan(dh/d(across)), in the
// angle meter's sign convention. The 3-D view draws it so that the rise near the caps shows.
#pragma once
#include <vector>

#include "analysis/slice_angle.hpp"
#include "engine/snapshot.hpp"

namespace repose {

struct HeightField {
    int across_bins = 0, z_bins = 0;
    double bin_m = 0, z_bin_m = 0, across0_m = 0;  // across0: centre of the first across bin
    SliceFrame frame;
    std::vector<double> height_m;   // across_bins * z_bins (index k * across_bins + i); NaN where empty
    std::vector<double> slope_deg;  // NaN where a neighbour is missing
    double height(int i, int k) const { return height_m[std::size_t(k) * across_bins + i]; }
    double slope(int i, int k) const { return slope_deg[std::size_t(k) * across_bins + i]; }
};

HeightField height_field(const Snapshot& s, double bin_m);

}  // namespace repose

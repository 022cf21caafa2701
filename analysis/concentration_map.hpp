// The solid fraction of a slab of the bed, |z - z_centre| < thickness / 2, on a square grid
// over the cross-section: what the paper's MRI images show. At each cell centre (x, y) it is
// the length of the chords that the grains cut through the slab along z, divided by the slab
// thickness; a Gaussian blur then stands for the imaging resolution.
#pragma once
#include <vector>

#include "engine/snapshot.hpp"

namespace repose {

struct ConcentrationMap {
    int cells = 0;                    // per side; the grid covers [-R, R]^2 in the snapshot's x and y
    double cell_m = 0, origin_m = 0;  // x (and y) of the first cell's centre
    std::vector<double> fraction;     // cells * cells, row j (y) after row j-1
    double at(int i, int j) const { return fraction[std::size_t(j) * cells + i]; }
};

ConcentrationMap concentration_map(const Snapshot& s, double z_centre_m, double thickness_m, double cell_m,
                                   double blur_sigma_m);

}  // namespace repose

// Filling the drum: how many grains a fill fraction means, their diameters, and where
// they start (a loose lattice with per-layer random offsets, so that the bed they settle
// into is random rather than crystalline).
#pragma once
#include <vector>

#include "engine.hpp"
#include "scene.hpp"

namespace repose {

std::vector<double> draw_diameters(const Scene& scene);      // for the fill fraction
std::vector<InitialGrain> lattice_fill(const Scene& scene);  // throws ConfigError if it does not fit

// The fraction of the drum's cross-section below the settled bed's surface, from the
// centre of the top grain of each axial-horizontal column (columns 2 d wide, central 80 %
// of the chord): the median of those heights is the surface.
double measure_fill_level(const Snapshot& snapshot, double mean_diameter_m);

}  // namespace repose

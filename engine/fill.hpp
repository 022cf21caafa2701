// Filling the drum: how many grains a fill fraction means, their diameters, and where
// they start (a loose lattice with per-layer random offsets, so that the bed they settle
// into is random rather than crystalline).
#pragma once
#include <cstdint>
#include <vector>

#include "physics_scene.hpp"
#include "snapshot.hpp"

namespace repose {

// A grain as a run starts from it: filled, read from a settled bed or given in the scene.
struct InitialGrain {
    std::uint32_t id;
    Vec3 position_m, velocity_m_s;
    double diameter_m;
};

std::vector<double> draw_diameters(const PhysicsScene& scene);      // for the fill fraction
std::vector<InitialGrain> lattice_fill(const PhysicsScene& scene);  // throws ConfigError if it does not fit

// The fraction of the drum's cross-section below the settled bed's surface, from the
// centre of the top grain of each axial-horizontal column (columns 2 d wide, central 80 %
// of the chord): the median of those heights is the surface.
double measure_fill_level(const Snapshot& snapshot, double mean_diameter_m);

}  // namespace repose

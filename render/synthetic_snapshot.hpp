// A bed made by a fixed procedure, not by the solver, for the image tests and the render
// bench: a solver change can then never pass for a renderer regression (or hide one).
// Grains sit on a jittered cubic lattice inside the drum, below a free surface through the
// axis whose angle follows the paper's profile Theta(z) = Theta_inf + dTheta (e^(-z/zeta) +
// e^(-(L-z)/zeta)); grains in the top layers flow downhill, the rest turn with the drum.
#pragma once
#include <cstdint>

#include "engine/snapshot.hpp"

namespace repose {

struct SyntheticBed {
    double radius_m = 0.035, length_m = 0.03, diameter_m = 0.0025;
    double theta_inf_deg = 40, delta_theta_deg = 4, zeta_m = 0.004;
    double omega_rpm = 20, gravity_m_s2 = 9.81;
    double time_s = 1.0;
    std::uint64_t seed = 1;
};

Snapshot synthetic_snapshot(const SyntheticBed& bed);
// The drum length that holds about `grains` grains (the rest of `bed` fixed).
double synthetic_length_for(const SyntheticBed& bed, std::size_t grains);

}  // namespace repose

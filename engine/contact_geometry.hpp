// What the force loop tells a contact law about one contact, and what a rotating law gives
// back. A wall is a partner of infinite mass and radius: its r_j is 0, its inverse mass 0,
// and its angular velocity the drum's.
#pragma once
#include <cstdint>

#include "vec3.hpp"

namespace repose {

struct ContactGeometry {
    double overlap;  // > 0 in contact
    Vec3 normal;     // partner -> grain i
    Vec3 v_rel;      // v_i - v_partner at the contact point, rotation of the grains left out
};

// A grain pair in contact: grain i, its list entry's partner j, the list entry k (where a law
// with memory keeps that contact's state).
struct PairContact {
    ContactGeometry g;
    std::size_t i, j;
    std::uint32_t entry;
    double r_i, r_j, inv_m_i, inv_m_j;
};

// A grain touching a wall slot (engine/drum_walls.hpp); `frictionless` for the mirror cap.
struct WallContact {
    ContactGeometry g;
    std::size_t i;
    int slot;
    double r_i, inv_m_i;
    bool frictionless;
};

// A rotating law's answer: the force on i (its partner gets the opposite) and the torques
// on both.
struct ContactForce {
    Vec3 force, torque_i, torque_j;
};

}  // namespace repose

// Grain state as contiguous arrays (structure of arrays of Vec3), in cell-sorted order
// for cache locality; `id` keeps each grain's identity across reorderings.
#pragma once
#include <cstdint>
#include <vector>

#include "drum_walls.hpp"
#include "huge_pages.hpp"
#include "vec3.hpp"

namespace repose {

struct Grains {
    std::vector<Vec3> position;
    std::vector<Vec3> velocity;
    std::vector<Vec3> force;
    std::vector<double> radius;
    std::vector<double> inv_mass;
    std::vector<std::uint32_t> id;
    std::vector<Vec3> wall_spring[kWallSlots];  // tangential spring xi, per grain: cylinder, nearer cap
    // Only for a law whose grains rotate (empty otherwise: the paper's grains do not).
    std::vector<Vec3> angular_velocity;
    std::vector<Vec3> torque;
    std::vector<double> inv_inertia;
    std::vector<Vec3> wall_rolling[kWallSlots];  // the rolling-resistance spring M_k, per grain and slot

    std::size_t size() const { return position.size(); }
    bool rotates() const { return !inv_inertia.empty(); }
    void resize(std::size_t n) {
        for (auto* a : {&position, &velocity, &force}) reserve_in_huge_pages(*a, n);
        for (auto& w : wall_spring) reserve_in_huge_pages(w, n);
        reserve_in_huge_pages(radius, n);
        reserve_in_huge_pages(inv_mass, n);
        position.resize(n);
        velocity.resize(n);
        force.resize(n);
        radius.resize(n);
        inv_mass.resize(n);
        id.resize(n);
        for (auto& w : wall_spring) w.resize(n);
    }
    void resize_rotation(std::size_t n) {
        angular_velocity.resize(n);
        torque.resize(n);
        inv_inertia.resize(n);
        for (auto& w : wall_rolling) w.resize(n);
    }
    std::size_t bytes() const {
        return position.capacity() * sizeof(Vec3) * (3 + kWallSlots) +
               (radius.capacity() + inv_mass.capacity()) * sizeof(double) + id.capacity() * sizeof(std::uint32_t) +
               (angular_velocity.capacity() + torque.capacity() + 2 * wall_rolling[0].capacity()) * sizeof(Vec3) +
               inv_inertia.capacity() * sizeof(double);
    }
};

// A solid sphere's 1 / I, I = (2/5) m r^2: one expression, so that a saved state's inertia
// can be checked bit for bit.
inline double inverse_inertia(double inv_mass, double radius) { return 2.5 * inv_mass / (radius * radius); }

}  // namespace repose

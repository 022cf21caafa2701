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
    std::vector<Vec3> wall_spring[kWallSlots];  // Eq. 3's xi, per grain: cylinder, nearer cap

    std::size_t size() const { return position.size(); }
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
    std::size_t bytes() const {
        return position.capacity() * sizeof(Vec3) * (3 + kWallSlots) +
               (radius.capacity() + inv_mass.capacity()) * sizeof(double) + id.capacity() * sizeof(std::uint32_t);
    }
};

}  // namespace repose

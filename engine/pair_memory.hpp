// A contact's memory (a law's tangential and rolling springs) belongs to its two grains, not
// to the neighbour-list entry that happened to hold it. Before a list rebuild each remembered
// contact is filed by its grains' ids, as seen from the grain of lower id (the spring on the
// other grain is its negative); afterwards it is found again for the new list's entries.
// Every touching pair is in the new list (it lies within the skin), so nothing is lost.
#pragma once
#include <cstdint>
#include <vector>

#include "vec3.hpp"

namespace repose {

// Per list entry k (grain i's partners()[k]), as seen from grain i.
struct PairMemory {
    std::vector<Vec3> spring, rolling;
};

struct CarriedContact {
    std::uint64_t ids;  // lower id << 32 | higher id
    Vec3 spring, rolling;
};

// The list as CSR: grain i's entries are [start[i], start[i + 1]) of partner; id by index.
// `carried` keeps its capacity between calls.
void collect_pair_memory(const std::vector<std::uint32_t>& start, const std::vector<std::uint32_t>& partner,
                         const std::vector<std::uint32_t>& id, const PairMemory& memory,
                         std::vector<CarriedContact>& carried);
// Memory for every entry of the new list: what `carried` holds for its pair, else zero.
void place_pair_memory(const std::vector<CarriedContact>& carried, const std::vector<std::uint32_t>& start,
                       const std::vector<std::uint32_t>& partner, const std::vector<std::uint32_t>& id,
                       PairMemory& memory);

}  // namespace repose

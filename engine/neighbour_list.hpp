// O(N) neighbour search: a cell grid over the drum's bounding box (cells no smaller than
// the largest contact distance plus the skin) sorts grains into cells; a half Verlet list
// (pairs i < j within r_i + r_j + skin) is built from it and reused until some grain may
// have moved more than half the skin. All buffers keep their capacity: no allocation per step.
#pragma once
#include <cstdint>
#include <vector>

#include "vec3.hpp"

namespace repose {

class NeighbourList {
public:
    // period_z_m > 0: z wraps round with that period (positions must lie in [0, period));
    // cells then tile the period exactly, and at least 3 of them must fit.
    void configure(Vec3 box_lo, Vec3 box_hi, double max_diameter_m, double skin_m, double period_z_m = 0);

    // Cell-sorting order for the current positions (grains in the same cell are adjacent).
    // order[k] = index of the grain that should come k-th.
    void cell_order(const std::vector<Vec3>& position, std::vector<std::uint32_t>& order);

    // Builds the half list for positions and radii (indices as given).
    void build(const std::vector<Vec3>& position, const std::vector<double>& radius);

    // Pairs of grain i: partners()[start(i) .. start(i+1)).
    std::uint32_t begin(std::size_t i) const { return start_[i]; }
    std::uint32_t end(std::size_t i) const { return start_[i + 1]; }
    const std::vector<std::uint32_t>& partners() const { return partner_; }

    // The list as built, to save and to restore (a restored list is used as it is).
    const std::vector<std::uint32_t>& starts() const { return start_; }
    void restore(std::vector<std::uint32_t> start, std::vector<std::uint32_t> partner) {
        start_ = std::move(start);
        partner_ = std::move(partner);
        measure_lead();
    }
    // How far ahead of a grain its list reaches: the largest partner index less the grain's
    // own (partners across a periodic seam, half the bed away, left out). The force loop
    // prefetches the partners' state this far ahead, where a large bed first reads it.
    std::size_t lead() const { return lead_; }

    double skin() const { return skin_; }
    std::size_t bytes() const;
    std::size_t pair_count() const { return partner_.size(); }

private:
    int cell_of(Vec3 p) const;
    void bin(const std::vector<Vec3>& position);
    static constexpr std::size_t kSortedMax = 64;
    void sort_by_gap(std::size_t first, float* gap);
    void measure_lead();
    std::size_t lead_ = 0;

    Vec3 lo_{};
    double cell_size_ = 1, inv_cell_ = 1, inv_cell_z_ = 1, skin_ = 0, period_ = 0;
    int nx_ = 1, ny_ = 1, nz_ = 1;
    std::vector<std::uint32_t> cell_start_;  // nx*ny*nz + 1
    std::vector<std::uint32_t> cell_grain_;  // grains sorted by cell
    std::vector<std::uint32_t> grain_cell_;
    std::vector<std::uint32_t> start_;
    std::vector<std::uint32_t> partner_;
};

}  // namespace repose

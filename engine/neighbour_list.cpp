#include "neighbour_list.hpp"

#include <algorithm>
#include <cmath>

namespace repose {

void NeighbourList::configure(Vec3 box_lo, Vec3 box_hi, double max_diameter_m, double skin_m, double period_z_m) {
    skin_ = skin_m;
    cell_size_ = max_diameter_m + skin_m;
    inv_cell_ = 1.0 / cell_size_;
    period_ = period_z_m;
    // One spare cell on each side: grains slightly outside the box (overlapping a wall)
    // still land in a valid cell.
    lo_ = box_lo - Vec3{cell_size_, cell_size_, cell_size_};
    Vec3 span = box_hi - lo_;
    nx_ = std::max(1, int(std::ceil(span.x * inv_cell_)) + 1);
    ny_ = std::max(1, int(std::ceil(span.y * inv_cell_)) + 1);
    nz_ = std::max(1, int(std::ceil(span.z * inv_cell_)) + 1);
    inv_cell_z_ = inv_cell_;
    if (period_ > 0) {  // whole cells, no less than the contact reach, tiling the period
        lo_.z = 0;
        nz_ = int(std::floor(period_ * inv_cell_));
        inv_cell_z_ = nz_ / period_;
    }
    cell_start_.assign(std::size_t(nx_) * ny_ * nz_ + 1, 0);
}

int NeighbourList::cell_of(Vec3 p) const {
    int ix = std::clamp(int((p.x - lo_.x) * inv_cell_), 0, nx_ - 1);
    int iy = std::clamp(int((p.y - lo_.y) * inv_cell_), 0, ny_ - 1);
    int iz = std::clamp(int((p.z - lo_.z) * inv_cell_z_), 0, nz_ - 1);
    // z slowest: a drum is long in z, so neighbouring cells in x and y stay close in memory.
    return (iz * ny_ + iy) * nx_ + ix;
}

void NeighbourList::bin(const std::vector<Vec3>& position) {
    const std::size_t n = position.size();
    grain_cell_.resize(n);
    cell_grain_.resize(n);
    std::fill(cell_start_.begin(), cell_start_.end(), 0u);
    for (std::size_t i = 0; i < n; ++i) {
        grain_cell_[i] = std::uint32_t(cell_of(position[i]));
        ++cell_start_[grain_cell_[i] + 1];
    }
    for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
    // Counting sort, stable in grain index: the order is deterministic.
    std::vector<std::uint32_t>& fill = start_;  // reuse as a cursor buffer
    fill.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_grain_[fill[grain_cell_[i]]++] = std::uint32_t(i);
}

void NeighbourList::cell_order(const std::vector<Vec3>& position, std::vector<std::uint32_t>& order) {
    bin(position);
    order.assign(cell_grain_.begin(), cell_grain_.end());
}

// Closest partners first. Between rebuilds the grains touching i are then mostly the
// first ones of its list, so the force loop's contact test runs taken...taken,
// not-taken...not-taken: a pattern the branch predictor learns, where the cell order's
// mixed outcomes (about 3 of a settled bed's 3.9 listed pairs touch) mispredict at random
// in a large bed. Lists are short (~4 partners in a monodisperse bed): insertion sort; a
// longer one (a wide size mix) stays in cell order.
void NeighbourList::sort_by_gap(std::size_t first, float* gap) {
    std::uint32_t* p = partner_.data() + first;
    const std::size_t count = partner_.size() - first;
    for (std::size_t k = 1; k < count; ++k) {
        const float g = gap[k];
        const std::uint32_t j = p[k];
        std::size_t m = k;
        for (; m > 0 && gap[m - 1] > g; --m) {
            gap[m] = gap[m - 1];
            p[m] = p[m - 1];
        }
        gap[m] = g;
        p[m] = j;
    }
}

void NeighbourList::build(const std::vector<Vec3>& position, const std::vector<double>& radius) {
    const std::size_t n = position.size();
    bin(position);
    start_.resize(n + 1);
    // Room for a quarter more pairs than last time, so that the list rarely grows (and
    // never doubles) as the bed moves.
    const std::size_t last = partner_.size();
    partner_.clear();
    float gap[kSortedMax];  // of grain i's partners: distance less r_j
    if (partner_.capacity() < last + last / 4) partner_.reserve(last + last / 4);
    for (std::size_t i = 0; i < n; ++i) {
        start_[i] = std::uint32_t(partner_.size());
        const Vec3 xi = position[i];
        const double ri = radius[i] + skin_;
        const int c = int(grain_cell_[i]);
        const int ix = c % nx_, iy = (c / nx_) % ny_, iz = c / (nx_ * ny_);
        for (int dz = -1; dz <= 1; ++dz) {
            int z = iz + dz;
            if (period_ > 0)
                z = (z + nz_) % nz_;  // nz >= 3: the three rows are distinct
            else if (z < 0 || z >= nz_)
                continue;
            for (int dy = -1; dy <= 1; ++dy) {
                int y = iy + dy;
                if (y < 0 || y >= ny_) continue;
                int row = (z * ny_ + y) * nx_;
                int x0 = std::max(ix - 1, 0), x1 = std::min(ix + 1, nx_ - 1);
                // Cells x0..x1 of one row are contiguous in cell_grain_.
                for (std::uint32_t k = cell_start_[row + x0]; k < cell_start_[row + x1 + 1]; ++k) {
                    std::uint32_t j = cell_grain_[k];
                    if (j <= i) continue;
                    double reach = ri + radius[j];
                    Vec3 d = position[j] - xi;
                    if (period_ > 0) d.z -= period_ * std::nearbyint(d.z / period_);  // nearest image
                    const double d2 = norm2(d);
                    if (d2 < reach * reach) {
                        const std::size_t m = partner_.size() - start_[i];
                        if (m < kSortedMax) gap[m] = float(std::sqrt(d2) - radius[j]);
                        partner_.push_back(j);
                    }
                }
            }
        }
        if (partner_.size() - start_[i] <= kSortedMax) sort_by_gap(start_[i], gap);
    }
    start_[n] = std::uint32_t(partner_.size());
    measure_lead();
    if (partner_.capacity() > partner_.size() + partner_.size() / 2 + 64) {
        // Growth by doubling overshot: trim to the same headroom.
        std::vector<std::uint32_t> trimmed;
        trimmed.reserve(partner_.size() + partner_.size() / 4);
        trimmed.assign(partner_.begin(), partner_.end());
        partner_.swap(trimmed);
    }
}

void NeighbourList::measure_lead() {
    const std::size_t n = start_.empty() ? 0 : start_.size() - 1;
    std::size_t lead = 0;
    for (std::size_t i = 0; i < n; ++i)
        for (std::uint32_t k = start_[i]; k < start_[i + 1]; ++k) {
            const std::size_t ahead = partner_[k] - i;  // partners have higher indices
            if (ahead < n / 2) lead = std::max(lead, ahead);
        }
    lead_ = lead;
}

std::size_t NeighbourList::bytes() const {
    return sizeof(std::uint32_t) * (cell_start_.capacity() + cell_grain_.capacity() + grain_cell_.capacity() +
                                    start_.capacity() + partner_.capacity());
}

}  // namespace repose

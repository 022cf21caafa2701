#include "pair_memory.hpp"

#include <algorithm>

namespace repose {

namespace {
std::uint64_t pair_key(std::uint32_t a, std::uint32_t b) {
    return std::uint64_t(std::min(a, b)) << 32 | std::max(a, b);
}
}  // namespace

void collect_pair_memory(const std::vector<std::uint32_t>& start, const std::vector<std::uint32_t>& partner,
                         const std::vector<std::uint32_t>& id, const PairMemory& memory,
                         std::vector<CarriedContact>& carried) {
    carried.clear();
    for (std::size_t i = 0; i + 1 < start.size(); ++i)
        for (std::uint32_t k = start[i]; k < start[i + 1]; ++k) {
            if (norm2(memory.spring[k]) == 0.0 && norm2(memory.rolling[k]) == 0.0) continue;
            const std::uint32_t a = id[i], b = id[partner[k]];
            const double sign = a < b ? 1.0 : -1.0;
            carried.push_back({pair_key(a, b), sign * memory.spring[k], sign * memory.rolling[k]});
        }
    std::sort(carried.begin(), carried.end(), [](const auto& p, const auto& q) { return p.ids < q.ids; });
}

void place_pair_memory(const std::vector<CarriedContact>& carried, const std::vector<std::uint32_t>& start,
                       const std::vector<std::uint32_t>& partner, const std::vector<std::uint32_t>& id,
                       PairMemory& memory) {
    memory.spring.assign(partner.size(), Vec3{});
    memory.rolling.assign(partner.size(), Vec3{});
    if (carried.empty()) return;
    for (std::size_t i = 0; i + 1 < start.size(); ++i)
        for (std::uint32_t k = start[i]; k < start[i + 1]; ++k) {
            const std::uint32_t a = id[i], b = id[partner[k]];
            const std::uint64_t key = pair_key(a, b);
            const auto at = std::lower_bound(carried.begin(), carried.end(), key,
                                             [](const CarriedContact& c, std::uint64_t k2) { return c.ids < k2; });
            if (at == carried.end() || at->ids != key) continue;
            const double sign = a < b ? 1.0 : -1.0;
            memory.spring[k] = sign * at->spring;
            memory.rolling[k] = sign * at->rolling;
        }
}

}  // namespace repose

// Room for a large array in 2 MiB pages where the kernel offers them on request
// (transparent huge pages in "madvise" mode, Debian's default). A million-grain engine
// first touches ~240 MB; in 4 KiB pages that is 60,000 page faults, which on a virtual
// machine cost more than the rest of the start-up together.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace repose {

// Reserves capacity for n elements and asks for huge pages over the whole 2 MiB pages
// inside the new block, before anything touches it. Small arrays are left alone.
template <class T>
void reserve_in_huge_pages(std::vector<T>& v, std::size_t n) {
    if (v.capacity() >= n) return;
    v.reserve(n);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
    const std::uintptr_t lo = (reinterpret_cast<std::uintptr_t>(v.data()) + kHuge - 1) & ~(kHuge - 1);
    const std::uintptr_t hi = (reinterpret_cast<std::uintptr_t>(v.data() + n)) & ~(kHuge - 1);
    if (hi > lo) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);  // advice: failure is harmless
#endif
}

}  // namespace repose

#pragma once
#include <cstddef>

namespace repose {
// Resident set size and its peak (bytes), from /proc/self/status; 0 if unavailable.
std::size_t resident_bytes();
std::size_t peak_resident_bytes();
}  // namespace repose

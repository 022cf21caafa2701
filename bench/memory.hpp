#pragma once
#include <cstddef>

namespace repose {
// Resident set size and its peak (bytes), from /proc/self/status; 0 if unavailable.
std::size_t resident_bytes();
std::size_t peak_resident_bytes();
// Resets the kernel's peak-RSS mark to the current RSS (Linux >= 4.0); false if it cannot.
bool reset_peak_resident();
}  // namespace repose

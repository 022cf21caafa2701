#include "memory.hpp"

#include <fstream>
#include <string>

namespace repose {
namespace {
std::size_t status_kb(const char* key) {
    std::ifstream in("/proc/self/status");
    std::string line;
    const std::string k = key;
    while (std::getline(in, line))
        if (line.compare(0, k.size(), k) == 0) return std::stoul(line.substr(k.size()));
    return 0;
}
}  // namespace
std::size_t resident_bytes() { return status_kb("VmRSS:") * 1024; }
std::size_t peak_resident_bytes() { return status_kb("VmHWM:") * 1024; }
bool reset_peak_resident() {
    std::ofstream out("/proc/self/clear_refs");
    out << "5";
    return bool(out);
}
}  // namespace repose

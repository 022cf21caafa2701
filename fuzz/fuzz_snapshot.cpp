// libFuzzer target: arbitrary bytes as a snapshot file. The reader must return a snapshot
// whose arrays agree in length, or throw std::runtime_error naming the file.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "io/snapshot_vtp.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::string path = "/tmp/repose-fuzz-" + std::to_string(::getpid()) + ".vtp";
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return 0;
    std::fwrite(data, 1, size, f);
    std::fclose(f);
    try {
        const repose::Snapshot s = repose::read_snapshot_vtp(path);
        const std::size_t n = s.id.size();
        if (s.position_m.size() != n || s.velocity_m_s.size() != n || s.diameter_m.size() != n) std::abort();
        for (double d : s.diameter_m)
            if (!(d > 0)) std::abort();
        if (!(s.drum_radius_m > 0) || !(s.drum_length_m > 0)) std::abort();
    } catch (const std::runtime_error& e) {
        if (std::string(e.what()).rfind(path, 0) != 0) {
            std::fprintf(stderr, "an error that does not name the file: %s\n", e.what());
            std::abort();
        }
    }
    return 0;
}

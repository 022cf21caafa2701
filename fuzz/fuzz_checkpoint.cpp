// libFuzzer target: arbitrary bytes as a checkpoint's body, with a valid CRC-32 appended so
// that the fuzzer explores what lies behind the checksum (bit flips are the CLI test's). The
// reader and the checks a resume makes must return or throw std::runtime_error; nothing may
// crash, hang or allocate what the file cannot hold.
#include <unistd.h>
#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "engine/engine.hpp"
#include "scene/scene_json.hpp"
#include "io/checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::string path = "/tmp/repose-fuzz-" + std::to_string(::getpid()) + ".ckpt";
    static const repose::Scene scene = repose::parse_scene(nlohmann::json::object());
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return 0;
    std::fwrite(data, 1, size, f);
    const auto crc = static_cast<std::uint32_t>(crc32(crc32(0L, Z_NULL, 0), data, static_cast<uInt>(size)));
    std::fwrite(&crc, 1, 4, f);
    std::fclose(f);
    try {
        const repose::Checkpoint c = repose::read_checkpoint(path);
        const repose::Grains& g = c.engine.grains;
        const std::size_t n = g.size();
        if (g.velocity.size() != n || g.force.size() != n || g.radius.size() != n || g.inv_mass.size() != n ||
            g.id.size() != n)
            return 0;  // the engine's restore refuses these (lengths checked there)
        repose::check_saved_grains(g, scene);
        if (c.header.contains("cursor")) (void)repose::cursor_from_json(c.header.at("cursor"));
    } catch (const std::runtime_error&) {
    } catch (const nlohmann::json::exception&) {
        // header.at on a non-object header: the run command wraps these as a damaged checkpoint
    }
    return 0;
}

// libFuzzer target: arbitrary bytes as a scene document. The parser must either accept
// the scene or throw ConfigError; anything else (another exception, a crash, a sanitizer
// report) is a finding. An accepted scene must round-trip through its JSON echo.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "scene/json_reader.hpp"
#include "scene/scene_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    repose::Scene scene;
    try {
        scene = repose::parse_scene(repose::parse_json_text(text, "fuzz.json"));
    } catch (const repose::ConfigError&) {
        return 0;
    }
    const nlohmann::json echo = repose::scene_to_json(scene);
    repose::Scene again;
    try {
        again = repose::parse_scene(echo);
    } catch (const repose::ConfigError& e) {
        std::fprintf(stderr, "the echo of an accepted scene is refused: %s\n%s\n", e.what(), echo.dump().c_str());
        std::abort();
    }
    if (repose::scene_to_json(again) != echo) {
        std::fprintf(stderr, "the echo does not round-trip:\n%s\n%s\n", echo.dump().c_str(),
                     repose::scene_to_json(again).dump().c_str());
        std::abort();
    }
    return 0;
}

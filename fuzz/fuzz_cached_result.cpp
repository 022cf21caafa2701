// libFuzzer target: arbitrary bytes as a cached result.json. The cache check must return a
// reason or "" and never crash, whatever the file holds (the figure set then runs the point
// again, or uses it).
#include <cstddef>
#include <cstdint>
#include <string>

#include "scene/json_reader.hpp"
#include "results/cached_result.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const nlohmann::json job = {
        {"drum", {{"radius_m", 0.015}, {"length_m", 0.016}, {"omega_rpm", 40}}},
        {"grains", {{"diameter_m", 0.002}}},
        {"phases", {{"settle_max_s", 0.2}, {"transient_rev", 0.25}, {"measure_rev", 0.75}}}};
    nlohmann::json result;
    try {
        result = repose::parse_json_text(std::string(reinterpret_cast<const char*>(data), size), "result.json");
    } catch (const repose::ConfigError&) {
        return 0;
    }
    (void)repose::cached_result_problem(result, job);
    return 0;
}

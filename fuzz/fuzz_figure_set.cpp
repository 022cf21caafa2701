// libFuzzer target: arbitrary bytes as a figure-set document (inline scene). Parsing,
// planning (every point's scene, keys, shared beds) and the figures' needs must either
// accept the set or throw ConfigError; anything else is a finding. Nothing runs.
#include <cstddef>
#include <cstdint>
#include <string>

#include "scene/json_reader.hpp"
#include "figures/figure_data.hpp"
#include "figures/figure_set.hpp"
#include "study/point_plan.hpp"
#include "figures/figure_plan.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const nlohmann::json doc = repose::parse_json_text(text, "fuzz.json");
        // A base_scene names a file: reading arbitrary paths (/dev/zero) is not the parser's concern.
        if (doc.is_object() && doc.contains("base_scene")) return 0;
        const repose::FigureSet set = repose::parse_figure_set(doc, "", "");
        const repose::Plan plan = repose::plan_points(set, "fuzz", /*check_fill=*/false);
        repose::check_figure_needs(set, plan);
        for (const auto& p : plan.points)
            if (p.key.size() != 16 || (p.bed >= 0 && std::size_t(p.bed) >= plan.beds.size())) __builtin_trap();
    } catch (const repose::ConfigError&) {}
    return 0;
}

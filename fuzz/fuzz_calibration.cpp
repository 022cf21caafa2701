// libFuzzer target: arbitrary bytes as a calibration file (inline scene). Parsing and every
// check before a run (parameters at their bounds, each condition's scene, the targets) must
// either accept the file or throw ConfigError; an accepted file must give a search that
// proposes its screen inside the bounds. Nothing runs.
#include <cstddef>
#include <cstdint>
#include <string>

#include "calibration/calibration_spec.hpp"
#include "calibration/response_surface_search.hpp"
#include "scene/json_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const nlohmann::json doc = repose::parse_json_text(text, "fuzz.json");
        // Files named in the document (base_scene, a CSV target) are not the parser's concern here.
        if (doc.is_object() && (doc.contains("base_scene") || text.find("\"csv\"") != std::string::npos)) return 0;
        const repose::CalibrationSpec spec = repose::parse_calibration(doc, "", "");
        std::vector<repose::Measured> targets;
        for (const auto& t : spec.targets) targets.push_back(t.measured);
        repose::ResponseSurfaceSearch search(spec.parameters, targets, spec.search);
        for (const auto& theta : search.propose())
            for (std::size_t j = 0; j < theta.size(); ++j)
                if (!(theta[j] >= spec.parameters[j].min && theta[j] <= spec.parameters[j].max)) __builtin_trap();
    } catch (const repose::ConfigError&) {}
    return 0;
}

// A whole scene: its physics (engine/physics_scene.hpp, all the engine reads), what to
// measure (analysis/analysis_spec.hpp), and what to write and draw. It is what a JSON scene
// becomes after scene_json.cpp has checked it and resolve_scene.hpp has filled the defaults
// that depend on the grains, and what result.json echoes.
#pragma once
#include <string>
#include <vector>

#include "analysis/analysis_spec.hpp"
#include "engine/physics_scene.hpp"
#include "render/render_request.hpp"

namespace repose {

struct OutputSpec {
    double snapshot_interval_s = 0.0;  // 0: derived, a tenth of a revolution
    bool snapshots = true;
    bool settled_bed = true;
    std::vector<RenderRequest> renders;
};

struct Scene : PhysicsScene {
    std::string name = "scene";
    std::string preset = "balanced";  // scene/presets.hpp: fast, balanced, accurate
    std::string material;             // scene/materials.hpp: a built-in material, "" for none
    OutputSpec output;
    AnalysisSpec analysis;
};

}  // namespace repose

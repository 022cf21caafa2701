// The defaults of a scene that depend on its grains, filled in once, in one place: the
// settle threshold (1 % of sqrt(g d)), the snapshot interval (a tenth of a revolution) and the
// angle meter's slice and column widths (2 d and d), d the mean diameter of the grains the
// run starts from. A run echoes (and hashes) the scene after this; the engine reads the
// physics as given and writes into nothing.
#pragma once
#include "engine/engine.hpp"
#include "scene/scene.hpp"

namespace repose {

void resolve_derived_defaults(Scene& scene, double mean_diameter_m);
// The scene with the defaults of the grains `engine` starts from (built from that scene).
Scene resolved_for(Scene scene, const Engine& engine);

}  // namespace repose

#include "resolve_scene.hpp"

#include "engine/run_phases.hpp"

namespace repose {

void resolve_derived_defaults(Scene& scene, double mean_diameter_m) {
    scene.phases.settle_rms_speed_m_s = settle_rms_threshold_m_s(scene, mean_diameter_m);
    if (scene.output.snapshot_interval_s == 0.0)
        scene.output.snapshot_interval_s = default_snapshot_interval_s(scene.drum.omega_rpm);
    if (scene.analysis.slice_width_m == 0.0)
        scene.analysis.slice_width_m = default_slice_width_m(
            mean_diameter_m, scene.drum.length_m, least_slices(scene.drum.mirror_axis, scene.drum.periodic_axis));
    if (scene.analysis.column_width_m == 0.0) scene.analysis.column_width_m = default_column_width_m(mean_diameter_m);
}

Scene resolved_for(Scene scene, const Engine& engine) {
    resolve_derived_defaults(scene, engine.mean_diameter_m());
    return scene;
}

}  // namespace repose

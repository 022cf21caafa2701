#include "physics_scene.hpp"

#include <algorithm>
#include <cmath>

namespace repose {

double settle_rms_threshold_m_s(const PhysicsScene& scene, double mean_diameter_m) {
    if (scene.phases.settle_rms_speed_m_s > 0.0) return scene.phases.settle_rms_speed_m_s;
    const double g = norm(scene.gravity_m_s2);
    return 0.01 * std::sqrt(std::max(g, 1e-12) * mean_diameter_m);
}

}  // namespace repose

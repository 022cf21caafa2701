// What the engine publishes: the state of every grain at one instant, in id order, with
// the drum's description so that a snapshot stands alone. Observers (angle meter, writers,
// renderer, checkpoints) receive it; none of them reaches into the engine.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "vec3.hpp"

namespace repose {

struct Snapshot {
    double time_s = 0;
    double drum_radius_m = 0, drum_length_m = 0;
    double drum_angle_rad = 0, omega_rad_s = 0;
    Vec3 gravity_m_s2;
    std::string phase;  // "settle", "transient", "measure", ...
    std::uint64_t step = 0;
    // The scene the state came from (result.json's scene_hash), where a file names it; the
    // engine leaves it empty.
    std::string scene_hash;
    std::vector<std::uint32_t> id;
    std::vector<Vec3> position_m;
    std::vector<Vec3> velocity_m_s;
    std::vector<double> diameter_m;
    std::size_t size() const { return id.size(); }
};

class SnapshotObserver {
public:
    virtual ~SnapshotObserver() = default;
    virtual void on_snapshot(const Snapshot& snapshot) = 0;
    virtual void on_finish() {}
};

}  // namespace repose

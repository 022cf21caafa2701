// The drum as a surface ParaView draws beside the snapshots: the cylinder wall and the end
// caps the scene has (none on a periodic axis; one at z = 0 for a half drum, whose z = L is a
// mirror), in the snapshots' frame (axis +z, centred on x = y = 0).
#pragma once
#include <string>

namespace repose {

struct DrumGeometry {
    double radius_m = 0, length_m = 0;
    bool cap_at_0 = true, cap_at_length = true;
};

// Writes `path` (.vtp) whole or not at all; throws std::runtime_error naming it.
void write_drum_vtp(const DrumGeometry& drum, const std::string& path);

}  // namespace repose

// The drum's grip on its bed: how fast the grains at the cylinder wall move against the
// wall itself. In the rolling regime the passive part of the bed turns with the drum as a
// rigid body, so the grains touching the wall move at nearly the wall's speed; a wall of low
// friction lets the bed slide back against it (the slipping regime of drum regime maps),
// and the grains at the wall lag. The angle of repose of a slipping bed is not the one of
// a bed that the drum carries, so the ratio tells which of the two a run measured.
#pragma once
#include <cmath>

#include "engine/snapshot.hpp"

namespace repose {

// Below this ratio the angle meter calls the regime "slipping": the wall no longer carries
// the bed. A rolling bed reads about 1 and a slipping one a few hundredths (at the paper's
// scale, docs/measuring.md); the threshold sits between with room on both sides.
constexpr double kSlippingSpeedRatio = 0.5;

struct WallSpeed {
    // sum over the wall grains of v_theta / sum of omega rho: 1 when they turn with the
    // drum, 0 when they stand still; NaN when no grain touches the wall or the drum is still.
    double ratio = NAN;
    int grains = 0;  // how many grains counted as touching the cylinder wall
};

// A grain touches the cylinder wall when its surface comes within gap_fraction of its own
// diameter of the wall (rho + d/2 >= R - gap_fraction d): the soft contacts' overlaps are a
// fraction of a percent of d, and the margin keeps a grain that bounces off for a step.
// v_theta is the grain's velocity along z^ x rho^, the drum's sense of rotation for omega > 0;
// omega rho is what it would be if it turned rigidly with the drum.
WallSpeed wall_speed_ratio(const Snapshot& snapshot, double gap_fraction = 0.05);

}  // namespace repose

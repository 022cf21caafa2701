// The four views of a drum, each drawn into an off-screen canvas and read back as an image:
//   endcap  - what the experimenters saw through the acrylic cap at z = 0: the grains within
//             a depth behind it, coloured by speed, the drum outline, the measured surface
//             line and the end-cap angle written on it;
//   middle  - the MRI-like cross-section at z = L/2: the solid fraction of a thin slab, with
//             the surface line and the middle angle;
//   3d      - the whole bed from an oblique camera, with the free surface as a height field
//             coloured by its local slope, so that the rise near the caps shows;
//   profile - Theta(z) over the snapshot window, with its error bars and the end-cap fit.
// A frame is prepared (overlays measured by the analysis code) and then drawn; the split lets
// a test alter an overlay and prove that the image comparison notices.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/slice_angle.hpp"
#include "engine/snapshot.hpp"
#include "render/image.hpp"

namespace repose {

class OffscreenCanvas;

enum class View { endcap, middle, surface_3d, profile };
View parse_view(const std::string& name);  // throws std::invalid_argument naming the views
std::string view_name(View view);
const char* view_names();  // "endcap, middle, 3d, profile"

struct ViewStyle {
    int width_px = 1280, height_px = 720;
    bool caption = true;
    std::string scene_name;
    double endcap_depth_m = 0;      // 0: 3 mean grain diameters
    double middle_thickness_m = 0;  // 0: 4 mean grain diameters
    double speed_max_m_s = 0;       // top of the speed colour bar; 0: from the frame
    double slice_width_m = 0;       // axial slice of the angle meter; 0: 2 mean diameters
    SliceSpec slice;                // column width 0: one mean diameter
    bool mirror_axis = false;       // a half drum: the profile is measured as the angle meter does for it
};

struct SurfaceLine {
    bool valid = false;
    double theta_deg = 0;
    Vec3 centre, direction;  // in the cross-section; direction is a unit vector
    double half_length_m = 0;
};
SurfaceLine rotated(const SurfaceLine& line, double degrees);

struct FrameInput {
    const Snapshot* snapshot = nullptr;  // every view but profile
    SurfaceLine line;                    // endcap, middle
    nlohmann::json profile;              // profile: the angle meter's results for the window
    std::string window_text;             // profile: the time window, for the caption
};

double mean_diameter_m(const Snapshot& s);
// Fills in the style's zero (derived) settings from the snapshot.
ViewStyle resolved_style(const ViewStyle& style, const Snapshot& s);
// Measures what `view` draws beside the grains (for `profile`, the angle meter on this one
// snapshot; a run's window is measured by the caller).
FrameInput prepare_frame(View view, const Snapshot& s, const ViewStyle& style);
// A speed colour range that holds most grains: the 99th percentile, rounded up.
double speed_range_m_s(const Snapshot& s);

Image render_view(OffscreenCanvas& canvas, View view, const FrameInput& input, const ViewStyle& style);
Image render_endcap(OffscreenCanvas& canvas, const FrameInput& input, const ViewStyle& style);
Image render_middle(OffscreenCanvas& canvas, const FrameInput& input, const ViewStyle& style);
Image render_surface_3d(OffscreenCanvas& canvas, const FrameInput& input, const ViewStyle& style);
Image render_profile(OffscreenCanvas& canvas, const FrameInput& input, const ViewStyle& style);

}  // namespace repose

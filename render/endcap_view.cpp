// The end-cap view (see views.hpp).
#include <vtkActor.h>
#include <vtkLookupTable.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>

#include <cstdio>

#include "render/offscreen_canvas.hpp"
#include "render/props.hpp"
#include "render/views.hpp"

namespace repose {

Image render_endcap(OffscreenCanvas& canvas, const FrameInput& input, const ViewStyle& style) {
    const Snapshot& s = *input.snapshot;
    const ViewStyle st = resolved_style(style, s);
    const int font = font_px_for(st.height_px);
    const Rgb ink{0.1, 0.1, 0.1}, line_colour{0.85, 0.1, 0.1};
    vtkRenderer* renderer = canvas.new_renderer(1, 1, 1);

    std::vector<std::uint32_t> members;
    std::vector<double> speed;
    for (std::size_t i = 0; i < s.size(); ++i)
        if (s.position_m[i].z < st.endcap_depth_m) {
            members.push_back(std::uint32_t(i));
            speed.push_back(norm(s.velocity_m_s[i]));
        }
    auto lut = ramp_lookup_table(0, st.speed_max_m_s);
    if (!members.empty()) renderer->AddActor(grains_actor(s, members, speed, lut, {}));
    renderer->AddActor(polyline_actor(circle_points(s.drum_radius_m, -1e-4 * s.drum_radius_m), ink, 2, true));
    char label[96];
    std::snprintf(label, sizeof label, "Theta end cap = %.1f deg", input.line.theta_deg);
    add_surface_line(renderer, input.line, -2e-4 * s.drum_radius_m, s.drum_radius_m, label, line_colour, font);
    renderer->AddActor2D(colour_bar(lut, "speed (m/s)", font, ink));
    if (st.caption) {
        char depth[64];
        std::snprintf(depth, sizeof depth, "   cap z = 0, depth %.3g mm", 1e3 * st.endcap_depth_m);
        renderer->AddActor2D(caption_actor(caption_text(st.scene_name, s) + depth, font, ink));
    }
    look_through_cap(renderer, s.drum_radius_m, slice_frame(s).up);
    return canvas.capture();
}

}  // namespace repose

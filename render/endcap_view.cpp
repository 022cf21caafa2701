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
    char label[96], depth[64];
    std::snprintf(label, sizeof label, "Theta end cap = %.1f deg (this snapshot)", input.line.theta_deg);
    std::snprintf(depth, sizeof depth, "   cap z = 0, depth %.3g mm", 1e3 * st.endcap_depth_m);
    add_cross_section_overlay(
        renderer, s, lut,
        {&input.line, label, "speed (m/s)", st.scene_name, st.caption ? depth : nullptr, font, ink, line_colour});
    return canvas.capture();
}

}  // namespace repose

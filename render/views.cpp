#include "views.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/analysis_spec.hpp"
#include "analysis/angle_meter.hpp"
#include "engine/units.hpp"
#include "render/offscreen_canvas.hpp"
#include "render/render_request.hpp"

namespace repose {

namespace {}

View parse_view(const std::string& name) {
    if (name == "endcap") return View::endcap;
    if (name == "middle") return View::middle;
    if (name == "3d") return View::surface_3d;
    if (name == "profile") return View::profile;
    throw std::invalid_argument("unknown view \"" + name + "\"; expected one of " + view_names());
}

std::string view_name(View view) {
    switch (view) {
        case View::endcap: return "endcap";
        case View::middle: return "middle";
        case View::surface_3d: return "3d";
        case View::profile: return "profile";
    }
    return "?";
}

const char* view_names() {
    static const std::string text = [] {
        std::string t;
        for (const auto& n : render_view_names()) t += (t.empty() ? "" : ", ") + n;
        return t;
    }();
    return text.c_str();
}

SurfaceLine rotated(const SurfaceLine& line, double degrees) {
    SurfaceLine out = line;
    const double a = degrees * kPi / 180, c = std::cos(a), s = std::sin(a);
    out.direction = {c * line.direction.x - s * line.direction.y, s * line.direction.x + c * line.direction.y, 0};
    out.theta_deg = line.theta_deg + degrees;
    return out;
}

double mean_diameter_m(const Snapshot& s) {
    double sum = 0;
    for (double d : s.diameter_m) sum += d;
    return s.size() ? sum / double(s.size()) : 0.0;
}

ViewStyle resolved_style(const ViewStyle& style, const Snapshot& s) {
    ViewStyle out = style;
    const double d = mean_diameter_m(s) > 0 ? mean_diameter_m(s) : 0.05 * s.drum_radius_m;
    if (out.endcap_depth_m <= 0) out.endcap_depth_m = 3 * d;
    if (out.middle_thickness_m <= 0) out.middle_thickness_m = 4 * d;
    if (out.slice_width_m <= 0)
        out.slice_width_m = default_slice_width_m(d, s.drum_length_m, least_slices(out.mirror_axis, false));
    if (out.slice.column_width_m <= 0) out.slice.column_width_m = default_column_width_m(d);
    if (out.speed_max_m_s <= 0) out.speed_max_m_s = speed_range_m_s(s);
    return out;
}

double speed_range_m_s(const Snapshot& s) {
    std::vector<double> speed(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) speed[i] = norm(s.velocity_m_s[i]);
    if (speed.empty()) return 1.0;
    auto at = speed.begin() + std::ptrdiff_t(0.99 * double(speed.size() - 1));
    std::nth_element(speed.begin(), at, speed.end());
    const double top = std::max(*at, 1e-6);
    const double decade = std::pow(10.0, std::floor(std::log10(top)));
    for (double step : {1.0, 2.0, 2.5, 5.0, 10.0})
        if (step * decade >= top) return step * decade;
    return 10 * decade;
}

namespace {

SurfaceLine surface_line(const Snapshot& s, double z_lo, double z_hi, const SliceSpec& spec) {
    SurfaceLine line;
    const SliceAngle a = measure_slice(s, z_lo, z_hi, spec);
    if (!a.valid) return line;
    const SliceFrame f = slice_frame(s);
    const double mid = 0.5 * (a.chord_lo_m + a.chord_hi_m);
    line.valid = true;
    line.theta_deg = a.theta_deg;
    line.centre = f.side * mid + f.up * (a.line_intercept_m + a.line_slope * mid);
    const Vec3 dir = f.side + f.up * a.line_slope;
    line.direction = dir * (1 / norm(dir));
    // Drawn over the whole chord the fit saw, a little beyond the central part it used.
    line.half_length_m = 0.5 * (a.chord_hi_m - a.chord_lo_m) * norm(dir) / std::max(spec.chord_fraction, 0.1) * 0.9;
    return line;
}

}  // namespace

FrameInput prepare_frame(View view, const Snapshot& s, const ViewStyle& style) {
    const ViewStyle st = resolved_style(style, s);
    FrameInput in;
    in.snapshot = &s;
    if (view == View::endcap) in.line = surface_line(s, -1e9, st.slice_width_m, st.slice);
    if (view == View::middle)
        in.line = surface_line(s, 0.5 * (s.drum_length_m - st.middle_thickness_m),
                               0.5 * (s.drum_length_m + st.middle_thickness_m), st.slice);
    if (view == View::profile) {
        AngleMeter meter({st.slice_width_m, st.slice, st.mirror_axis});
        meter.on_snapshot(s);
        in.profile = meter.results();
        char buf[64];
        std::snprintf(buf, sizeof buf, "t = %.3f s (1 snapshot)", s.time_s);
        in.window_text = buf;
    }
    return in;
}

Image render_view(OffscreenCanvas& canvas, View view, const FrameInput& input, const ViewStyle& style) {
    if (canvas.width() != style.width_px || canvas.height() != style.height_px)
        throw RenderError("canvas is " + std::to_string(canvas.width()) + "x" + std::to_string(canvas.height()) +
                          ", the style asks for " + std::to_string(style.width_px) + "x" +
                          std::to_string(style.height_px));
    if (view != View::profile && !input.snapshot) throw RenderError("view " + view_name(view) + " needs a snapshot");
    switch (view) {
        case View::endcap: return render_endcap(canvas, input, style);
        case View::middle: return render_middle(canvas, input, style);
        case View::surface_3d: return render_surface_3d(canvas, input, style);
        case View::profile: return render_profile(canvas, input, style);
    }
    throw RenderError("unknown view");
}

}  // namespace repose

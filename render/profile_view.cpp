// Theta(z) over the snapshot window with the end-cap fit (see views.hpp).
#include <vtkRenderer.h>
#include <vtkTextActor.h>

#include <cmath>
#include <cstdio>

#include "render/math_text.hpp"
#include "analysis/profile_fit.hpp"
#include "render/chart.hpp"
#include "render/offscreen_canvas.hpp"
#include "render/props.hpp"
#include "render/views.hpp"

namespace repose {

namespace {
double number(const nlohmann::json& j, const char* key) {
    return j.contains(key) && j[key].is_number() ? j[key].get<double>() : NAN;
}
}  // namespace

Image render_profile(OffscreenCanvas& canvas, const FrameInput& input, const ViewStyle& style) {
    const nlohmann::json& r = input.profile;
    if (!r.contains("theta_profile"))
        throw RenderError("profile view: the angle meter found no profile (no snapshots?)");
    const int font = font_px_for(style.height_px);
    vtkRenderer* renderer = canvas.new_renderer(1, 1, 1);

    ChartSeries raw{"Theta per slice (mean, block error)", {}, {}, {}, false, {0.12, 0.35, 0.7}, 2};
    for (const auto& p : r["theta_profile"]["raw"]) {
        raw.x.push_back(100 * number(p, "z_m"));
        raw.y.push_back(number(p, "theta_deg"));
        raw.err.push_back(number(p, "err_deg"));
    }
    ChartSpec spec{"", "z (cm)", "Theta (deg)", {raw}, {}, {}};
    const double length_m = r.value("slice_width_m", 0.0) * r.value("slices", 0);
    if (length_m > 0) spec.x_range = std::make_pair(0.0, 100 * length_m);
    char title[200] = "Theta(z): no fit";
    if (r.contains("fit")) {
        const auto& f = r["fit"];
        const double ti = number(f, "theta_inf_deg"), dt = number(f, "delta_theta_deg"), zeta = number(f, "zeta_m");
        // The law's length: the drum's, or twice the half drum's when the far cap is a mirror.
        const double law_length_m = std::isfinite(number(f, "length_m")) ? number(f, "length_m") : length_m;
        if (std::isfinite(ti) && std::isfinite(dt) && std::isfinite(zeta) && length_m > 0) {
            ChartSeries curve{
                "fit Theta_inf + dTheta (e^-z/zeta + e^-(L-z)/zeta)", {}, {}, {}, true, {0.85, 0.2, 0.1}, 2.5};
            for (int k = 0; k <= 200; ++k) {
                const double z = length_m * k / 200;
                curve.x.push_back(100 * z);
                curve.y.push_back(profile_model(z, law_length_m, ti, dt, zeta));
            }
            spec.series.push_back(curve);
            std::snprintf(title, sizeof title,
                          "Theta_inf = %.2f +- %.2f deg,  dTheta = %.2f +- %.2f deg,  zeta = %.3g +- %.2g cm", ti,
                          number(f, "theta_inf_err_deg"), dt, number(f, "delta_theta_err_deg"), 100 * zeta,
                          100 * number(f, "zeta_err_m"));
        } else if (f.contains("zeta_note")) {
            std::snprintf(title, sizeof title, "Theta(z): %s", f["zeta_note"].get<std::string>().c_str());
        }
    }
    spec.title = title;
    // As a journal prints them: Greek letters and the degree sign (render/math_text.hpp).
    for (std::string* text : {&spec.title, &spec.x_title, &spec.y_title}) *text = math_text(*text);
    for (ChartSeries& s : spec.series) s.name = math_text(s.name);
    const int caption_px = style.caption ? 2 * font : 0;
    draw_chart(renderer, spec, style.width_px, style.height_px, font, caption_px);
    if (style.caption)
        renderer->AddActor2D(
            caption_actor(style.scene_name + "   " + input.window_text, int(font * 0.85), {0.3, 0.3, 0.3}));
    return canvas.capture();
}

}  // namespace repose

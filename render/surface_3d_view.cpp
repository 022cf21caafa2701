// The oblique 3-D view with the free surface as a height field (see views.hpp).
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "analysis/height_field.hpp"
#include "render/offscreen_canvas.hpp"
#include "render/props.hpp"
#include "render/views.hpp"

namespace repose {

namespace {

// The surface mesh: one vertex per bin centre, quads where all four corners have a slope,
// over the central 80 % of each z row's chord (at its ends the surface bends into the wall).
vtkSmartPointer<vtkActor> surface_actor(const HeightField& h, vtkLookupTable* lut, double lift_m) {
    std::vector<char> keep(h.height_m.size(), 0);
    for (int k = 0; k < h.z_bins; ++k) {
        int lo = h.across_bins, hi = -1;
        for (int i = 0; i < h.across_bins; ++i)
            if (!std::isnan(h.height(i, k))) lo = std::min(lo, i), hi = std::max(hi, i);
        const double mid = 0.5 * (lo + hi), half = 0.4 * (hi - lo);
        for (int i = 0; i < h.across_bins; ++i) keep[std::size_t(k) * h.across_bins + i] = std::abs(i - mid) <= half;
    }
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    vtkNew<vtkDoubleArray> slope;
    slope->SetName("slope_deg");
    std::vector<vtkIdType> vertex(h.height_m.size(), -1);
    for (int k = 0; k < h.z_bins; ++k)
        for (int i = 0; i < h.across_bins; ++i) {
            const double height = h.height(i, k), angle = h.slope(i, k);
            if (std::isnan(height) || std::isnan(angle) || !keep[std::size_t(k) * h.across_bins + i]) continue;
            const double across = h.across0_m + i * h.bin_m;
            Vec3 p = h.frame.side * across + h.frame.up * (height + lift_m);
            p.z = (k + 0.5) * h.z_bin_m;
            vertex[std::size_t(k) * h.across_bins + i] = points->InsertNextPoint(p.x, p.y, p.z);
            slope->InsertNextValue(angle);
        }
    vtkNew<vtkCellArray> quads;
    for (int k = 0; k + 1 < h.z_bins; ++k)
        for (int i = 0; i + 1 < h.across_bins; ++i) {
            const vtkIdType q[4] = {
                vertex[std::size_t(k) * h.across_bins + i], vertex[std::size_t(k) * h.across_bins + i + 1],
                vertex[std::size_t(k + 1) * h.across_bins + i + 1], vertex[std::size_t(k + 1) * h.across_bins + i]};
            if (std::all_of(q, q + 4, [](vtkIdType v) { return v >= 0; })) quads->InsertNextCell(4, q);
        }
    vtkNew<vtkPolyData> poly;
    poly->SetPoints(points);
    poly->SetPolys(quads);
    poly->GetPointData()->SetScalars(slope);
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(poly);
    mapper->SetLookupTable(lut);
    mapper->UseLookupTableScalarRangeOn();
    mapper->ScalarVisibilityOn();
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetAmbient(0.35);
    actor->GetProperty()->SetDiffuse(0.7);
    return actor;
}

// A colour range for the slopes: the 5th to 95th percentile over the central 60 % of the
// chord (where the angle meter reads the surface; the ends bend into the wall), widened to
// whole degrees.
std::pair<double, double> slope_range(const HeightField& h) {
    std::vector<double> v;
    for (int k = 0; k < h.z_bins; ++k)
        for (int i = 0; i < h.across_bins; ++i) {
            const double a = h.slope(i, k), across = h.across0_m + i * h.bin_m;
            if (!std::isnan(a) && std::abs(across) <= 0.3 * h.across_bins * h.bin_m) v.push_back(a);
        }
    if (v.size() < 2) return {0, 90};
    std::sort(v.begin(), v.end());
    double lo = std::floor(v[v.size() / 20]), hi = std::ceil(v[v.size() - 1 - v.size() / 20]);
    if (hi <= lo) hi = lo + 1;
    return {lo, hi};
}

}  // namespace

Image render_surface_3d(OffscreenCanvas& canvas, const FrameInput& input, const ViewStyle& style) {
    const Snapshot& s = *input.snapshot;
    const ViewStyle st = resolved_style(style, s);
    const int font = font_px_for(st.height_px);
    const Rgb ink{0.1, 0.1, 0.1};
    const double d = mean_diameter_m(s) > 0 ? mean_diameter_m(s) : 0.05 * s.drum_radius_m;
    const double R = s.drum_radius_m, L = s.drum_length_m;
    vtkRenderer* renderer = canvas.new_renderer(1, 1, 1);

    std::vector<std::uint32_t> all(s.size());
    std::iota(all.begin(), all.end(), 0u);
    if (!all.empty()) renderer->AddActor(grains_actor(s, all, {}, nullptr, {0.86, 0.8, 0.68}));
    // Surface bins two grains wide: narrower ones follow single grains and make the slope noisy.
    const HeightField h = height_field(s, 2 * d);
    const auto [lo, hi] = slope_range(h);
    auto lut = ramp_lookup_table(lo, hi);
    renderer->AddActor(surface_actor(h, lut, 0.25 * d));  // above the average top, over most bumps
    for (double z : {0.0, L}) renderer->AddActor(polyline_actor(circle_points(R, z), ink, 1.5, true));
    const SliceFrame f = slice_frame(s);
    for (double sign : {-1.0, 1.0}) {  // the wall's silhouette at the two sides and the bottom
        const Vec3 p = f.side * (sign * R);
        renderer->AddActor(polyline_actor({p, p + Vec3{0, 0, L}}, ink, 1.5));
    }
    const Vec3 bottom = f.up * (-R);
    renderer->AddActor(polyline_actor({bottom, bottom + Vec3{0, 0, L}}, ink, 1.5));
    renderer->AddActor2D(colour_bar(lut, "local slope (deg)", font, ink));
    if (st.caption)
        renderer->AddActor2D(caption_actor(caption_text(st.scene_name, s) + "   surface: local slope", font, ink));

    // From above the rising side of the surface, a little off the axis, so the caps show.
    vtkCamera* camera = renderer->GetActiveCamera();
    const Vec3 centre{0, 0, 0.5 * L};
    const Vec3 view_dir = f.up * 1.0 + f.side * 0.45 + Vec3{0, 0, -0.9};
    const double dist = 2.2 * std::max(L, 2 * R);
    const Vec3 eye = centre + view_dir * (dist / norm(view_dir));
    camera->SetFocalPoint(centre.x, centre.y, centre.z);
    camera->SetPosition(eye.x, eye.y, eye.z);
    camera->SetViewUp(f.up.x, f.up.y, f.up.z);
    camera->SetViewAngle(30);
    renderer->ResetCamera();
    camera->Zoom(1.25);
    renderer->ResetCameraClippingRange();
    return canvas.capture();
}

}  // namespace repose

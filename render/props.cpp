#include "props.hpp"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkOpenGLSphereMapper.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "analysis/slice_angle.hpp"
#include "engine/units.hpp"
#include "render/views.hpp"

namespace repose {

namespace {

void style_text(vtkTextProperty* t, int font_px, Rgb colour) {
    t->SetFontSize(font_px);
    t->SetColor(colour[0], colour[1], colour[2]);
    t->SetFontFamilyToArial();
    t->BoldOff();
    t->ItalicOff();
    t->ShadowOff();
}
}  // namespace

vtkSmartPointer<vtkLookupTable> ramp_lookup_table(double lo, double hi) {
    // Viridis at eight stops, interpolated to 256 entries.
    static const double stops[8][3] = {{0.267, 0.005, 0.329}, {0.275, 0.194, 0.496}, {0.213, 0.359, 0.552},
                                       {0.153, 0.497, 0.558}, {0.122, 0.633, 0.530}, {0.288, 0.758, 0.428},
                                       {0.626, 0.854, 0.223}, {0.993, 0.906, 0.144}};
    auto lut = vtkSmartPointer<vtkLookupTable>::New();
    lut->SetNumberOfTableValues(256);
    for (int k = 0; k < 256; ++k) {
        const double t = k / 255.0 * 7;
        const int a = std::min(6, int(t));
        const double f = t - a;
        lut->SetTableValue(k, stops[a][0] + f * (stops[a + 1][0] - stops[a][0]),
                           stops[a][1] + f * (stops[a + 1][1] - stops[a][1]),
                           stops[a][2] + f * (stops[a + 1][2] - stops[a][2]), 1.0);
    }
    lut->SetRange(lo, hi);
    lut->UseBelowRangeColorOff();
    lut->UseAboveRangeColorOff();
    return lut;
}

vtkSmartPointer<vtkLookupTable> grey_lookup_table(double lo, double hi) {
    auto lut = vtkSmartPointer<vtkLookupTable>::New();
    lut->SetNumberOfTableValues(256);
    for (int k = 0; k < 256; ++k) lut->SetTableValue(k, k / 255.0, k / 255.0, k / 255.0, 1.0);
    lut->SetRange(lo, hi);
    return lut;
}

vtkSmartPointer<vtkActor> grains_actor(const Snapshot& s, const std::vector<std::uint32_t>& members,
                                       const std::vector<double>& values, vtkLookupTable* lut, Rgb colour) {
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    points->SetNumberOfPoints(vtkIdType(members.size()));
    vtkNew<vtkFloatArray> radius;
    radius->SetName("radius");
    radius->SetNumberOfValues(vtkIdType(members.size()));
    vtkNew<vtkUnsignedCharArray> colours;
    colours->SetName("colour");
    colours->SetNumberOfComponents(3);
    colours->SetNumberOfTuples(vtkIdType(members.size()));
    vtkNew<vtkCellArray> vertices;  // the sphere mapper draws vertex cells only
    vertices->AllocateExact(vtkIdType(members.size()), vtkIdType(members.size()));
    for (std::size_t k = 0; k < members.size(); ++k) {
        const std::uint32_t g = members[k];
        points->SetPoint(vtkIdType(k), s.position_m[g].x, s.position_m[g].y, s.position_m[g].z);
        radius->SetValue(vtkIdType(k), 0.5 * s.diameter_m[g]);
        unsigned char c[3];
        if (lut) {
            const unsigned char* rgba = lut->MapValue(values[k]);
            std::copy_n(rgba, 3, c);
        } else {
            for (int i = 0; i < 3; ++i) c[i] = static_cast<unsigned char>(std::lround(255 * colour[i]));
        }
        colours->SetTypedTuple(vtkIdType(k), c);
        vtkIdType id = vtkIdType(k);
        vertices->InsertNextCell(1, &id);
    }
    vtkNew<vtkPolyData> poly;
    poly->SetPoints(points);
    poly->SetVerts(vertices);
    poly->GetPointData()->AddArray(radius);
    poly->GetPointData()->SetScalars(colours);
    vtkNew<vtkOpenGLSphereMapper> mapper;
    mapper->SetInputData(poly);
    mapper->SetScaleArray("radius");
    mapper->SetColorModeToDirectScalars();
    mapper->ScalarVisibilityOn();
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetAmbient(0.25);
    actor->GetProperty()->SetDiffuse(0.8);
    actor->GetProperty()->SetSpecular(0.1);
    return actor;
}

vtkSmartPointer<vtkActor> polyline_actor(const std::vector<Vec3>& pts, Rgb colour, double width_px, bool closed) {
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    for (const Vec3& p : pts) points->InsertNextPoint(p.x, p.y, p.z);
    vtkNew<vtkCellArray> lines;
    const vtkIdType n = vtkIdType(pts.size());
    lines->InsertNextCell(n + (closed ? 1 : 0));
    for (vtkIdType k = 0; k < n; ++k) lines->InsertCellPoint(k);
    if (closed) lines->InsertCellPoint(0);
    vtkNew<vtkPolyData> poly;
    poly->SetPoints(points);
    poly->SetLines(lines);
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(poly);
    mapper->ScalarVisibilityOff();
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(colour[0], colour[1], colour[2]);
    actor->GetProperty()->SetLineWidth(float(width_px));
    actor->GetProperty()->LightingOff();
    return actor;
}

std::vector<Vec3> circle_points(double radius_m, double z_m, int segments) {
    std::vector<Vec3> out(segments);
    for (int k = 0; k < segments; ++k)
        out[k] = {radius_m * std::cos(2 * kPi * k / segments), radius_m * std::sin(2 * kPi * k / segments), z_m};
    return out;
}

vtkSmartPointer<vtkTextActor> caption_actor(const std::string& text, int font_px, Rgb colour) {
    return screen_text(text, font_px / 2, font_px / 2, font_px, colour, false);
}

vtkSmartPointer<vtkScalarBarActor> colour_bar(vtkLookupTable* lut, const std::string& title, int font_px,
                                              Rgb text_colour) {
    auto bar = vtkSmartPointer<vtkScalarBarActor>::New();
    bar->SetLookupTable(lut);
    bar->SetTitle(title.c_str());
    bar->SetNumberOfLabels(5);
    bar->SetLabelFormat("%.2g");
    bar->UnconstrainedFontSizeOn();
    style_text(bar->GetTitleTextProperty(), font_px, text_colour);
    style_text(bar->GetLabelTextProperty(), int(font_px * 0.85), text_colour);
    bar->SetOrientationToVertical();
    bar->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    bar->GetPositionCoordinate()->SetValue(0.88, 0.15);
    bar->SetWidth(0.1);
    bar->SetHeight(0.7);
    bar->SetBarRatio(0.3);
    return bar;
}

void look_through_cap(vtkRenderer* renderer, double radius_m, Vec3 up) {
    vtkCamera* camera = renderer->GetActiveCamera();
    camera->ParallelProjectionOn();
    camera->SetFocalPoint(0, 0, 0);
    camera->SetPosition(0, 0, -10 * radius_m);
    camera->SetViewUp(up.x, up.y, up.z);
    camera->SetParallelScale(1.12 * radius_m);
    camera->SetClippingRange(1 * radius_m, 1000 * radius_m);
}

void add_surface_line(vtkRenderer* renderer, const SurfaceLine& line, double z_m, double radius_m,
                      const std::string& label, Rgb colour, int font_px) {
    int* size = renderer->GetRenderWindow()->GetSize();
    if (!line.valid) {
        renderer->AddActor2D(screen_text("no surface line (too few surface grains)", font_px / 2, size[1] - 2 * font_px,
                                         font_px, colour, true));
        return;
    }
    // Where the line leaves the drum: |c + t u| = R, so t = -c.u +- sqrt((c.u)^2 - |c|^2 + R^2).
    Vec3 c{line.centre.x, line.centre.y, 0};
    const double cu = dot(c, line.direction), disc = cu * cu - dot(c, c) + radius_m * radius_m;
    double t_lo = -line.half_length_m, t_hi = line.half_length_m;
    if (disc > 0) {
        t_lo = std::max(t_lo, -cu - std::sqrt(disc));
        t_hi = std::min(t_hi, -cu + std::sqrt(disc));
    }
    Vec3 a = c + line.direction * t_lo, b = c + line.direction * t_hi;
    a.z = b.z = z_m;
    renderer->AddActor(polyline_actor({a, b}, colour, std::max(2.0, font_px / 6.0)));
    renderer->AddActor2D(screen_text(label, font_px / 2, size[1] - 2 * font_px, font_px, colour, true));
}

vtkSmartPointer<vtkTextActor> screen_text(const std::string& text, int x_px, int y_px, int font_px, Rgb colour,
                                          bool bold) {
    auto actor = vtkSmartPointer<vtkTextActor>::New();
    actor->SetInput(text.c_str());
    style_text(actor->GetTextProperty(), font_px, colour);
    actor->GetTextProperty()->SetBold(bold);
    actor->SetDisplayPosition(x_px, y_px);
    return actor;
}

void add_cross_section_overlay(vtkRenderer* renderer, const Snapshot& s, vtkLookupTable* lut,
                               const CrossSectionOverlay& o) {
    renderer->AddActor(polyline_actor(circle_points(s.drum_radius_m, -1e-4 * s.drum_radius_m), o.ink, 2, true));
    add_surface_line(renderer, *o.line, -2e-4 * s.drum_radius_m, s.drum_radius_m, o.angle_label, o.line_colour,
                     o.font_px);
    renderer->AddActor2D(colour_bar(lut, o.bar_title, o.font_px, o.ink));
    if (o.caption_suffix)
        renderer->AddActor2D(caption_actor(caption_text(o.scene_name, s) + o.caption_suffix, o.font_px, o.ink));
    look_through_cap(renderer, s.drum_radius_m, slice_frame(s).up);
}

std::string caption_text(const std::string& scene_name, const Snapshot& s) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s   t = %.3f s   Omega = %.3g rpm   %zu grains", scene_name.c_str(), s.time_s,
                  rpm_from_rad_s(s.omega_rad_s), s.size());
    return buf;
}

int font_px_for(int height_px, double at_720) { return std::max(11, int(std::lround(at_720 * height_px / 720.0))); }

}  // namespace repose

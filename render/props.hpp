// The pieces the views are built from: grains as sphere impostors, the drum outline, lines,
// labels placed in the scene, the caption and colour bars. Each returns a prop to add.
#pragma once
#include <vtkSmartPointer.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/snapshot.hpp"

class vtkActor;
class vtkActor2D;
class vtkLookupTable;
class vtkRenderer;
class vtkScalarBarActor;
class vtkTextActor;

namespace repose {

using Rgb = std::array<double, 3>;

// A colour map over [lo, hi] (a perceptually even blue-to-yellow ramp like viridis).
vtkSmartPointer<vtkLookupTable> ramp_lookup_table(double lo, double hi);
vtkSmartPointer<vtkLookupTable> grey_lookup_table(double lo, double hi);

// The grains `members` of `s` as spheres, coloured through `lut` by `values` (one per
// member) or, when `lut` is null, all in `colour`.
vtkSmartPointer<vtkActor> grains_actor(const Snapshot& s, const std::vector<std::uint32_t>& members,
                                       const std::vector<double>& values, vtkLookupTable* lut, Rgb colour);
// A polyline through `points`; closed draws a loop.
vtkSmartPointer<vtkActor> polyline_actor(const std::vector<Vec3>& points, Rgb colour, double width_px,
                                         bool closed = false);
std::vector<Vec3> circle_points(double radius_m, double z_m, int segments = 180);

// A line of text at a pixel position from the bottom left.
vtkSmartPointer<vtkTextActor> screen_text(const std::string& text, int x_px, int y_px, int font_px, Rgb colour,
                                          bool bold);
// The caption: one line at the bottom left.
vtkSmartPointer<vtkTextActor> caption_actor(const std::string& text, int font_px, Rgb colour);
vtkSmartPointer<vtkScalarBarActor> colour_bar(vtkLookupTable* lut, const std::string& title, int font_px,
                                              Rgb text_colour);

struct SurfaceLine;
// A parallel camera on the axis looking from z < 0 towards +z (through the cap at z = 0),
// with "up" against gravity and the drum filling most of the image height.
void look_through_cap(vtkRenderer* renderer, double radius_m, Vec3 up);
// The surface line at axial position z, clipped to the drum (radius_m), and `label` in the
// top left corner in the line's colour.
void add_surface_line(vtkRenderer* renderer, const SurfaceLine& line, double z_m, double radius_m,
                      const std::string& label, Rgb colour, int font_px);

// What the end-cap and middle views draw over their cross-section: the drum outline, the
// surface line with its angle, the colour bar, the caption (when `caption_suffix` is not
// null) and the camera through the cap.
struct CrossSectionOverlay {
    const SurfaceLine* line;
    std::string angle_label, bar_title, scene_name;
    const char* caption_suffix;  // null: no caption
    int font_px;
    Rgb ink, line_colour;
};
void add_cross_section_overlay(vtkRenderer* renderer, const Snapshot& s, vtkLookupTable* lut,
                               const CrossSectionOverlay& o);

// "name  t = 1.234 s  Omega = 20 rpm"
std::string caption_text(const std::string& scene_name, const Snapshot& s);
// A font size that scales with the image (14 px at 720 rows).
int font_px_for(int height_px, double at_720 = 18);

}  // namespace repose

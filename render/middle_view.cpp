// The MRI-like middle view (see views.hpp).
#include <vtkImageActor.h>
#include <vtkImageData.h>
#include <vtkImageMapToColors.h>
#include <vtkImageMapper3D.h>
#include <vtkImageProperty.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>

#include <cmath>
#include <cstdio>

#include "analysis/concentration_map.hpp"
#include "render/offscreen_canvas.hpp"
#include "render/props.hpp"
#include "render/views.hpp"

namespace repose {

Image render_middle(OffscreenCanvas& canvas, const FrameInput& input, const ViewStyle& style) {
    const Snapshot& s = *input.snapshot;
    const ViewStyle st = resolved_style(style, s);
    const int font = font_px_for(st.height_px);
    const Rgb ink{0.92, 0.92, 0.92}, line_colour{1.0, 0.35, 0.2};
    const double d = mean_diameter_m(s) > 0 ? mean_diameter_m(s) : 0.05 * s.drum_radius_m;
    vtkRenderer* renderer = canvas.new_renderer(0.08, 0.08, 0.1);

    // Cells small enough that a grain spans several; a blur of a third of a grain stands
    // for the imaging resolution.
    const ConcentrationMap map = concentration_map(s, 0.5 * s.drum_length_m, st.middle_thickness_m, d / 6, d / 3);
    vtkNew<vtkImageData> image;
    image->SetDimensions(map.cells, map.cells, 1);
    image->SetSpacing(map.cell_m, map.cell_m, 1);
    image->SetOrigin(map.origin_m, map.origin_m, 0);
    image->AllocateScalars(VTK_DOUBLE, 1);
    auto* values = static_cast<double*>(image->GetScalarPointer());
    for (int j = 0; j < map.cells; ++j)
        for (int i = 0; i < map.cells; ++i) {
            const double x = map.origin_m + i * map.cell_m, y = map.origin_m + j * map.cell_m;
            values[std::size_t(j) * map.cells + i] = std::hypot(x, y) <= s.drum_radius_m ? map.at(i, j) : NAN;
        }
    auto lut = grey_lookup_table(0, 0.7);
    lut->SetNanColor(0.08, 0.08, 0.1, 1);
    vtkNew<vtkImageMapToColors> colours;
    colours->SetInputData(image);
    colours->SetLookupTable(lut);
    colours->SetOutputFormatToRGB();
    vtkNew<vtkImageActor> actor;
    actor->GetMapper()->SetInputConnection(colours->GetOutputPort());
    actor->InterpolateOff();
    renderer->AddActor(actor);

    char label[96], slab[80];
    std::snprintf(label, sizeof label, "Theta middle = %.1f deg (this snapshot)", input.line.theta_deg);
    std::snprintf(slab, sizeof slab, "   slice z = L/2, %.3g mm thick", 1e3 * st.middle_thickness_m);
    add_cross_section_overlay(
        renderer, s, lut,
        {&input.line, label, "solid fraction", st.scene_name, st.caption ? slab : nullptr, font, ink, line_colour});
    return canvas.capture();
}

}  // namespace repose

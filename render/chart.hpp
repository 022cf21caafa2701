// Scientific line and point charts drawn with VTK's chart module off screen: axis titles
// with units, a legend, and error bars (VTK 9.1's plots have none, so each series' bars are
// drawn as a second plot of vertical segments). The profile view uses it; so can reports.
#pragma once
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "render/props.hpp"

class vtkRenderer;

namespace repose {

struct ChartSeries {
    std::string name;               // legend entry; empty: not in the legend
    std::vector<double> x, y, err;  // err empty: no bars; NaN points are skipped
    bool line = false;              // line through the points, else markers
    Rgb colour{0, 0, 0};
    double width_px = 2;
    bool diamond = false;  // diamond markers (e.g. for reference data), else circles
};

struct ChartSpec {
    std::string title, x_title, y_title;
    std::vector<ChartSeries> series;
    std::optional<std::pair<double, double>> x_range, y_range;  // default: from the data
    double legend_room = 0.25;   // free space above the data for the legend, as a fraction of the y span
    bool legend_left = false;    // legend in the top-left corner (else top-right)
    bool legend_below = false;   // legend under the plot, outside it (legend_room then unused)
    double marker_scale = 0.45;  // marker size in units of the font size
    bool x_log = false;          // a logarithmic x axis (every x must be positive)
    int font_px = 0;             // text size; 0: from the canvas height (render_chart)
};

// Fills `renderer` (width x height px) with the chart, leaving `bottom_margin_px` free
// below it; font sizes follow `font_px`.
void draw_chart(vtkRenderer* renderer, const ChartSpec& spec, int width_px, int height_px, int font_px,
                int bottom_margin_px = 0);

}  // namespace repose

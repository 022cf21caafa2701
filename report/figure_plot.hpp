// A figure's numbers as a chart: PNG and SVG, drawn off screen by VTK (render/chart.hpp).
#pragma once
#include <string>
#include <vector>

#include "render/chart.hpp"
#include "figures/figure_data.hpp"

namespace repose {

// The chart of a figure. A figure with nothing simulated says so in its title.
// math: the names as a journal prints them (report/math_text.hpp); false keeps the ASCII.
ChartSpec figure_chart(const FigureData& figure, bool math = true);
// The canvas height for a chart of `height_px`: a legend under the plot (a long one) adds
// its lines, and the chart keeps the text size of `height_px`, so that the plot itself is
// the size of a chart with its legend inside.
int fit_legend(ChartSpec& spec, int height_px);
// Writes DIR/ID.png and DIR/ID.svg (sized by fit_legend); returns their file names.
std::vector<std::string> write_figure_files(const FigureData& figure, int width_px, int height_px,
                                            const std::string& dir);

}  // namespace repose

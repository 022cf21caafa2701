// A chart as files: PNG through the off-screen canvas and SVG (vector) from the same VTK
// context scene, for the figures of a report.
#pragma once
#include <string>

#include "render/chart.hpp"
#include "render/image.hpp"

namespace repose {

class OffscreenCanvas;

// Draws `spec` on the canvas (its size) and returns the pixels; with svg_path, also writes
// the same drawing as SVG there (atomic: a temporary, then a rename).
Image render_chart(OffscreenCanvas& canvas, const ChartSpec& spec, const std::string& svg_path = "",
                   const std::string& pdf_path = "");

}  // namespace repose

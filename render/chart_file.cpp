#include "chart_file.hpp"

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkRenderer.h>
#include <vtkSVGExporter.h>

#include <filesystem>
#include <unistd.h>

#include "render/offscreen_canvas.hpp"
#include "render/props.hpp"

namespace repose {

Image render_chart(OffscreenCanvas& canvas, const ChartSpec& spec, const std::string& svg_path) {
    vtkRenderer* renderer = canvas.new_renderer(1, 1, 1);
    draw_chart(renderer, spec, canvas.width(), canvas.height(),
               spec.font_px > 0 ? spec.font_px : font_px_for(canvas.height()));
    Image image = canvas.capture();
    if (svg_path.empty()) return image;
    // The same scene, as drawn, exported as vectors.
    const std::string tmp = svg_path + ".tmp." + std::to_string(::getpid());
    vtkNew<vtkSVGExporter> exporter;
    exporter->SetRenderWindow(canvas.window());
    exporter->SetFileName(tmp.c_str());
    exporter->SetTitle(spec.title.c_str());
    exporter->SetDrawBackground(true);
    exporter->TextAsPathOn();  // browsers draw SVG text objects at odd sizes (see vtkSVGExporter.h)
    exporter->Write();
    std::error_code ec;
    if (!std::filesystem::exists(tmp) || std::filesystem::file_size(tmp, ec) == 0) {
        std::filesystem::remove(tmp, ec);
        throw RenderError("cannot write the SVG " + svg_path);
    }
    std::filesystem::rename(tmp, svg_path);
    return image;
}

}  // namespace repose

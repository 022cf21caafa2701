#include "chart_file.hpp"

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkPDFExporter.h>
#include <vtkRenderer.h>
#include <vtkSVGExporter.h>

#include <filesystem>
#include <unistd.h>

#include "render/offscreen_canvas.hpp"
#include "render/props.hpp"

namespace repose {

namespace {

// Writes `path` through `write` (an exporter's Write on a temporary name), renamed when whole.
template <class Exporter>
void export_whole(Exporter& exporter, const std::string& path, const char* what) {
    const std::string tmp = path + ".tmp." + std::to_string(::getpid());
    exporter->SetFileName(tmp.c_str());
    exporter->Write();
    std::error_code ec;
    if (!std::filesystem::exists(tmp) || std::filesystem::file_size(tmp, ec) == 0) {
        std::filesystem::remove(tmp, ec);
        throw RenderError(std::string("cannot write the ") + what + " " + path);
    }
    std::filesystem::rename(tmp, path);
}

}  // namespace

Image render_chart(OffscreenCanvas& canvas, const ChartSpec& spec, const std::string& svg_path,
                   const std::string& pdf_path) {
    vtkRenderer* renderer = canvas.new_renderer(1, 1, 1);
    draw_chart(renderer, spec, canvas.width(), canvas.height(),
               spec.font_px > 0 ? spec.font_px : font_px_for(canvas.height()));
    Image image = canvas.capture();
    // The same scene, as drawn, exported as vectors: SVG with its text as paths (browsers draw
    // SVG text objects at odd sizes, see vtkSVGExporter.h), PDF with its text as text (a
    // journal's copy editor can search and replace it).
    if (!svg_path.empty()) {
        vtkNew<vtkSVGExporter> exporter;
        exporter->SetRenderWindow(canvas.window());
        exporter->SetTitle(spec.title.c_str());
        exporter->SetDrawBackground(true);
        exporter->TextAsPathOn();
        export_whole(exporter, svg_path, "SVG");
    }
    if (!pdf_path.empty()) {
        vtkNew<vtkPDFExporter> exporter;
        exporter->SetRenderWindow(canvas.window());
        exporter->SetTitle(spec.title.c_str());
        export_whole(exporter, pdf_path, "PDF");
    }
    return image;
}

}  // namespace repose

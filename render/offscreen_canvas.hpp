// A VTK render window that draws into an OSMesa context of its own: no X server, no
// DISPLAY, no GPU (Mesa's llvmpipe rasterises on the CPU). One canvas belongs to the
// thread that created it; a thread may hold several (one per image size).
#pragma once
#include <memory>
#include <stdexcept>
#include <string>

#include "render/image.hpp"

class vtkGenericOpenGLRenderWindow;
class vtkRenderer;

namespace repose {

struct RenderError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

class OffscreenCanvas {
public:
    // Throws RenderError when OSMesa cannot give an OpenGL 3.2 core context.
    OffscreenCanvas(int width_px, int height_px);
    ~OffscreenCanvas();
    OffscreenCanvas(const OffscreenCanvas&) = delete;
    OffscreenCanvas& operator=(const OffscreenCanvas&) = delete;

    int width() const { return width_; }
    int height() const { return height_; }
    vtkGenericOpenGLRenderWindow* window();
    // A fresh renderer for the next frame (the previous frame's props are dropped).
    vtkRenderer* new_renderer(double r = 1, double g = 1, double b = 1);
    // Renders the window and reads the pixels back.
    Image capture();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    int width_, height_;
};

}  // namespace repose

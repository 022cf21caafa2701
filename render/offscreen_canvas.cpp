#include "offscreen_canvas.hpp"

#include <GL/osmesa.h>
#include <vtkCallbackCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <vtkWindowToImageFilter.h>

#include <vtkAutoInit.h>

#include <vector>

// The OpenGL implementations of VTK's rendering classes register themselves through these;
// done here, a program that renders need not include any VTK header itself.
VTK_MODULE_INIT(vtkRenderingOpenGL2);
VTK_MODULE_INIT(vtkRenderingFreeType);
VTK_MODULE_INIT(vtkRenderingContextOpenGL2);

namespace repose {

struct OffscreenCanvas::Impl {
    OSMesaContext context = nullptr;
    std::vector<unsigned char> buffer;  // OSMesa's default framebuffer; VTK draws in its own
    vtkNew<vtkGenericOpenGLRenderWindow> window;
    vtkNew<vtkCallbackCommand> make_current;
    int width = 0, height = 0;

    void bind() {
        if (!OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, width, height))
            throw RenderError("OSMesa: cannot make the off-screen context current");
    }
};

OffscreenCanvas::OffscreenCanvas(int width_px, int height_px) : impl_(new Impl), width_(width_px), height_(height_px) {
    if (width_px <= 0 || height_px <= 0 || width_px > 16384 || height_px > 16384)
        throw RenderError("image size " + std::to_string(width_px) + "x" + std::to_string(height_px) +
                          " px: expected 1-16384 pixels each way");
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              24,
                              OSMESA_STENCIL_BITS,
                              8,
                              OSMESA_ACCUM_BITS,
                              0,
                              OSMESA_PROFILE,
                              OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION,
                              3,
                              OSMESA_CONTEXT_MINOR_VERSION,
                              2,
                              0};
    impl_->context = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!impl_->context)
        throw RenderError(
            "OSMesa could not create an OpenGL 3.2 core context (is libosmesa6 installed, and Mesa's "
            "llvmpipe driver available?); nothing was rendered");
    impl_->width = width_px;
    impl_->height = height_px;
    impl_->buffer.assign(std::size_t(width_px) * height_px * 4, 0);
    impl_->bind();

    vtkGenericOpenGLRenderWindow* w = impl_->window;
    w->SetSize(width_px, height_px);
    w->SetIsDirect(true);
    w->SetSupportsOpenGL(true);
    w->SetIsCurrent(true);
    w->SetReadyForRendering(true);
    w->SetOffScreenRendering(1);
    w->SetMultiSamples(0);  // no anti-aliasing: renders are deterministic and comparable
    w->SetUseOffScreenBuffers(true);
    impl_->make_current->SetClientData(impl_.get());
    impl_->make_current->SetCallback(
        [](vtkObject*, unsigned long, void* self, void*) { static_cast<Impl*>(self)->bind(); });
    w->AddObserver(vtkCommand::WindowMakeCurrentEvent, impl_->make_current);
}

OffscreenCanvas::~OffscreenCanvas() {
    impl_->window->Finalize();
    OSMesaDestroyContext(impl_->context);
}

vtkGenericOpenGLRenderWindow* OffscreenCanvas::window() { return impl_->window; }

vtkRenderer* OffscreenCanvas::new_renderer(double r, double g, double b) {
    impl_->bind();
    vtkRendererCollection* old = impl_->window->GetRenderers();
    while (old->GetNumberOfItems() > 0) impl_->window->RemoveRenderer(old->GetFirstRenderer());
    vtkNew<vtkRenderer> renderer;
    renderer->SetBackground(r, g, b);
    impl_->window->AddRenderer(renderer);
    return renderer;  // the window holds the reference
}

Image OffscreenCanvas::capture() {
    impl_->bind();
    impl_->window->Render();
    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(impl_->window);
    grab->SetInputBufferTypeToRGB();
    grab->ReadFrontBufferOff();
    grab->ShouldRerenderOff();
    grab->Update();
    vtkImageData* data = grab->GetOutput();
    int dims[3];
    data->GetDimensions(dims);
    Image out{dims[0], dims[1], std::vector<std::uint8_t>(std::size_t(dims[0]) * dims[1] * 3)};
    const auto* src = static_cast<const std::uint8_t*>(data->GetScalarPointer());
    const std::size_t row = std::size_t(dims[0]) * 3;
    for (int y = 0; y < dims[1]; ++y)
        std::copy_n(src + std::size_t(dims[1] - 1 - y) * row, row, &out.rgb[std::size_t(y) * row]);
    return out;
}

}  // namespace repose

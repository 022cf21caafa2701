// Two C symbols that make Debian's X11-only VTK 9.1 draw into an OSMesa context. They must
// live in the executable (the dynamic linker resolves them there before the libraries' own),
// which is why this file is an object library linked into each program, not into a static
// library. See shared notes "headless VTK": GLEW's glewInit loads the GL functions, then
// fails on GLX, and VTK treats any non-zero code as fatal.
#include <GL/glew.h>
#include <dlfcn.h>

extern "C" {

// From GL/osmesa.h, which cannot be included after glew.h (glew.h undefines GLAPI).
typedef void (*OSMESAproc)();
OSMESAproc OSMesaGetProcAddress(const char* funcName);

GLenum glewInit(void) {
    using Fn = GLenum (*)(void);
    static Fn real = reinterpret_cast<Fn>(dlsym(RTLD_NEXT, "glewInit"));
    if (!real) return GLEW_ERROR_NO_GL_VERSION;
    glewExperimental = GL_TRUE;  // core profile: load every entry point the driver has
    GLenum code = real();
    // Only the GLX part failed: there is no X display, and none is needed.
    if (code == GLEW_ERROR_GLX_VERSION_11_ONLY || code == GLEW_ERROR_NO_GLX_DISPLAY) return GLEW_OK;
    return code;
}

// GLEW asks GLX for entry points; OSMesa has them all.
void (*glXGetProcAddressARB(const GLubyte* name))(void) {
    return reinterpret_cast<void (*)(void)>(OSMesaGetProcAddress(reinterpret_cast<const char*>(name)));
}
void (*glXGetProcAddress(const GLubyte* name))(void) {
    return reinterpret_cast<void (*)(void)>(OSMesaGetProcAddress(reinterpret_cast<const char*>(name)));
}

}  // extern "C"

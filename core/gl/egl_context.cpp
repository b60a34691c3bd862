#include "gl/gl_context.hpp"

#include <glad/egl.h>
#include <glad/gl.h>

#include <dlfcn.h>

#include <string>

namespace atl::gl {
namespace {

using GetProcAddressFn = ProcAddress (*)(const char *);

class EglLibrary {
public:
    EglLibrary() {
        handle_ = dlopen("libEGL.so.1", RTLD_NOW | RTLD_LOCAL);
        if (!handle_)
            throw ContextError(std::string("cannot load libEGL.so.1 (") + dlerror() +
                               "); install libegl1 and Mesa's EGL driver (libegl-mesa0)");
        get_proc_ = reinterpret_cast<GetProcAddressFn>(dlsym(handle_, "eglGetProcAddress"));
        if (!get_proc_) throw ContextError("libEGL.so.1 has no eglGetProcAddress");
    }
    ~EglLibrary() { dlclose(handle_); }
    EglLibrary(const EglLibrary &) = delete;
    EglLibrary &operator=(const EglLibrary &) = delete;

    ProcAddress lookup(const char *name) const {
        // Core EGL 1.5 entry points are exported directly; extensions come from eglGetProcAddress.
        if (void *symbol = dlsym(handle_, name)) return reinterpret_cast<ProcAddress>(symbol);
        return get_proc_(name);
    }

private:
    void *handle_ = nullptr;
    GetProcAddressFn get_proc_ = nullptr;
};

const EglLibrary *g_egl = nullptr;

GLADapiproc egl_loader(const char *name) { return g_egl->lookup(name); }

class HeadlessContext final : public Context {
public:
    HeadlessContext() {
        g_egl = &library_;
        if (!gladLoadEGL(EGL_NO_DISPLAY, egl_loader))
            throw ContextError("cannot load EGL client functions from libEGL.so.1");
        const char *client_ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
        if (!client_ext || std::string(client_ext).find("EGL_MESA_platform_surfaceless") == std::string::npos)
            throw ContextError("EGL lacks EGL_MESA_platform_surfaceless; headless rendering needs "
                               "Mesa's EGL (libegl-mesa0)");
        // Without a display glad can only assume EGL 1.4, so the 1.5 entry point is fetched here.
        auto get_platform_display =
            reinterpret_cast<PFNEGLGETPLATFORMDISPLAYPROC>(library_.lookup("eglGetPlatformDisplay"));
        if (!get_platform_display) throw ContextError("libEGL.so.1 lacks eglGetPlatformDisplay (EGL 1.5)");
        display_ = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        EGLint major = 0, minor = 0;
        if (display_ == EGL_NO_DISPLAY || !eglInitialize(display_, &major, &minor))
            throw ContextError("eglInitialize failed on the surfaceless platform (error 0x" + hex(eglGetError()) + ")");
        // Reload with the display so display extensions resolve too.
        gladLoadEGL(display_, egl_loader);
        if (!eglBindAPI(EGL_OPENGL_API)) throw ContextError("eglBindAPI(EGL_OPENGL_API) failed");

        const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                         EGL_NONE};
        EGLConfig config = nullptr;
        EGLint count = 0;
        if (!eglChooseConfig(display_, config_attribs, &config, 1, &count) || count < 1)
            config = nullptr; // EGL_KHR_no_config_context: Mesa accepts a context without one
        const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                          4,
                                          EGL_CONTEXT_MINOR_VERSION,
                                          5,
                                          EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                          EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                          EGL_CONTEXT_OPENGL_DEBUG,
                                          EGL_TRUE,
                                          EGL_NONE};
        context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attribs);
        if (context_ == EGL_NO_CONTEXT)
            throw ContextError("cannot create an OpenGL 4.5 core context (EGL error 0x" + hex(eglGetError()) +
                               "); Mesa 20+ with llvmpipe provides one");
        if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
            throw ContextError("eglMakeCurrent without a surface failed (EGL error 0x" + hex(eglGetError()) + ")");
        set_current_loader(this);
        if (!gladLoadGL(current_proc_address)) throw ContextError("cannot load OpenGL functions through EGL");
        GLint gl_major = 0, gl_minor = 0;
        glGetIntegerv(GL_MAJOR_VERSION, &gl_major);
        glGetIntegerv(GL_MINOR_VERSION, &gl_minor);
        if (gl_major * 10 + gl_minor < 45)
            throw ContextError("the EGL context is OpenGL " + std::to_string(gl_major) + "." +
                               std::to_string(gl_minor) + ", Atoll needs 4.5 core");
    }

    ~HeadlessContext() override {
        if (display_ != EGL_NO_DISPLAY) {
            eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
            if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
            eglTerminate(display_);
        }
        set_current_loader(nullptr);
        g_egl = nullptr;
    }

    ProcAddress get_proc_address(const char *name) const override { return library_.lookup(name); }

private:
    static std::string hex(EGLint value) {
        char buffer[16];
        std::snprintf(buffer, sizeof buffer, "%04x", static_cast<unsigned>(value));
        return buffer;
    }

    EglLibrary library_;
    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLContext context_ = EGL_NO_CONTEXT;
};

} // namespace

std::unique_ptr<Context> create_headless_context() { return std::make_unique<HeadlessContext>(); }

} // namespace atl::gl

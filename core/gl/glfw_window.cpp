#include "gl/glfw_window.hpp"

#include <glad/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <string>

namespace atl::gl {
namespace {
std::string last_glfw_error() {
    const char *description = nullptr;
    const int code = glfwGetError(&description);
    return code == GLFW_NO_ERROR ? std::string("no GLFW error reported")
                                 : std::string(description ? description : "unknown GLFW error");
}

class GlfwWindow final : public Window {
public:
    GlfwWindow(const std::string &title, uint32_t width, uint32_t height, bool visible) {
        if (!glfwInit())
            throw ContextError("cannot initialise GLFW (" + last_glfw_error() +
                               "); a window needs a display: set DISPLAY or run under Xvfb");
        glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
        glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
        glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
        glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
        glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, GLFW_TRUE);
        glfwWindowHint(GLFW_VISIBLE, visible ? GLFW_TRUE : GLFW_FALSE);
        window_ = glfwCreateWindow(static_cast<int>(width), static_cast<int>(height), title.c_str(), nullptr, nullptr);
        if (!window_) {
            const std::string why = last_glfw_error();
            glfwTerminate();
            throw ContextError("cannot create an OpenGL 4.5 core window (" + why + ")");
        }
        glfwMakeContextCurrent(window_);
        set_current_loader(this);
        if (!gladLoadGL(current_proc_address)) throw ContextError("cannot load OpenGL functions through GLFW");
    }
    ~GlfwWindow() override {
        set_current_loader(nullptr);
        glfwDestroyWindow(window_);
        glfwTerminate();
    }
    ProcAddress get_proc_address(const char *name) const override { return glfwGetProcAddress(name); }
    void *native() const override { return window_; }
    bool should_close() const override { return glfwWindowShouldClose(window_); }
    void swap_buffers() override { glfwSwapBuffers(window_); }
    void poll_events() override { glfwPollEvents(); }
    std::pair<uint32_t, uint32_t> framebuffer_size() const override {
        int w = 0, h = 0;
        glfwGetFramebufferSize(window_, &w, &h);
        return {static_cast<uint32_t>(w), static_cast<uint32_t>(h)};
    }

private:
    GLFWwindow *window_ = nullptr;
};
} // namespace

std::unique_ptr<Window> create_window(const std::string &title, uint32_t width, uint32_t height, bool visible) {
    return std::make_unique<GlfwWindow>(title, width, height, visible);
}

} // namespace atl::gl

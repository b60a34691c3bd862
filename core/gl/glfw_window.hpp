// A GLFW window with a current OpenGL 4.5 core context: what the viewer renders into.
#pragma once

#include "gl/gl_context.hpp"

#include <cstdint>
#include <utility>

namespace atl::gl {

class Window : public Context {
public:
    virtual void *native() const = 0; // GLFWwindow*, for the GUI backend
    virtual bool should_close() const = 0;
    virtual void swap_buffers() = 0;
    virtual void poll_events() = 0;
    virtual std::pair<uint32_t, uint32_t> framebuffer_size() const = 0;
};

// Throws ContextError naming what is missing (a display, GL 4.5 core).
std::unique_ptr<Window> create_window(const std::string &title, uint32_t width, uint32_t height, bool visible = true);

} // namespace atl::gl

#include "gl/gl_context.hpp"

#include "util/log.hpp"

#include <glad/gl.h>

namespace atl::gl {
namespace {
const Context *g_current = nullptr;

const char *severity_name(GLenum severity) {
    switch (severity) {
    case GL_DEBUG_SEVERITY_HIGH: return "high";
    case GL_DEBUG_SEVERITY_MEDIUM: return "medium";
    default: return "low";
    }
}

void GLAD_API_PTR debug_callback(GLenum source, GLenum type, GLuint id, GLenum severity, GLsizei,
                                 const GLchar *message, const void *) {
    // Push/pop group markers arrive as notifications; they are labels, not news.
    if (severity == GL_DEBUG_SEVERITY_NOTIFICATION || type == GL_DEBUG_TYPE_PUSH_GROUP ||
        type == GL_DEBUG_TYPE_POP_GROUP)
        return;
    // Compile errors are reported by the shader loader, mapped to file and line.
    if (source == GL_DEBUG_SOURCE_SHADER_COMPILER) return;
    auto level = type == GL_DEBUG_TYPE_ERROR ? log::Level::error : log::Level::warning;
    log::write(level, "GL debug (" + std::string(severity_name(severity)) + ", id " +
                          std::to_string(id) + "): " + message);
}
} // namespace

std::string Context::version() const {
    auto s = reinterpret_cast<const char *>(glGetString(GL_VERSION));
    return s ? s : "";
}

std::string Context::renderer() const {
    auto s = reinterpret_cast<const char *>(glGetString(GL_RENDERER));
    return s ? s : "";
}

void set_current_loader(const Context *context) { g_current = context; }

ProcAddress current_proc_address(const char *name) {
    return g_current ? g_current->get_proc_address(name) : nullptr;
}

void enable_debug_output() {
    if (!GLAD_GL_KHR_debug && !GLAD_GL_VERSION_4_3) return;
    glEnable(GL_DEBUG_OUTPUT);
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
    glDebugMessageCallback(debug_callback, nullptr);
}

} // namespace atl::gl

#include "gl/gl_context.hpp"

#include "util/log.hpp"

#include <glad/gl.h>

#include <cstdio>
#include <vector>

namespace atl::gl {
namespace {
const Context *g_current = nullptr;

// KHR_debug error messages since the last take_errors(): they say which call failed and why,
// where glGetError gives only a code. Bounded, since errors outside any pass may repeat every
// frame until someone drains them.
std::vector<std::string> g_error_messages;
constexpr std::size_t kMaxErrorMessages = 8;
std::size_t g_dropped_messages = 0;

const char *error_name(GLenum error) {
    switch (error) {
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    case GL_STACK_OVERFLOW: return "GL_STACK_OVERFLOW";
    case GL_STACK_UNDERFLOW: return "GL_STACK_UNDERFLOW";
    case GL_CONTEXT_LOST: return "GL_CONTEXT_LOST";
    default: return "unknown GL error";
    }
}

const char *severity_name(GLenum severity) {
    switch (severity) {
    case GL_DEBUG_SEVERITY_HIGH: return "high";
    case GL_DEBUG_SEVERITY_MEDIUM: return "medium";
    default: return "low";
    }
}

void GLAD_API_PTR debug_callback(GLenum source, GLenum type, GLuint id, GLenum severity, GLsizei, const GLchar *message,
                                 const void *) {
    // Push/pop group markers arrive as notifications; they are labels, not news.
    if (severity == GL_DEBUG_SEVERITY_NOTIFICATION || type == GL_DEBUG_TYPE_PUSH_GROUP ||
        type == GL_DEBUG_TYPE_POP_GROUP)
        return;
    // Compile errors are reported by the shader loader, mapped to file and line.
    if (source == GL_DEBUG_SOURCE_SHADER_COMPILER) return;
    if (type == GL_DEBUG_TYPE_ERROR) {
        if (g_error_messages.size() < kMaxErrorMessages) g_error_messages.emplace_back(message);
        else ++g_dropped_messages;
    }
    auto level = type == GL_DEBUG_TYPE_ERROR ? log::Level::error : log::Level::warning;
    log::write(level,
               "GL debug (" + std::string(severity_name(severity)) + ", id " + std::to_string(id) + "): " + message);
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

ProcAddress current_proc_address(const char *name) { return g_current ? g_current->get_proc_address(name) : nullptr; }

void enable_debug_output() {
    if (!GLAD_GL_KHR_debug && !GLAD_GL_VERSION_4_3) return;
    glEnable(GL_DEBUG_OUTPUT);
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
    glDebugMessageCallback(debug_callback, nullptr);
}

std::string take_errors() {
    std::string codes;
    // glGetError keeps one flag per code; a lost context may report itself on every call.
    for (int i = 0; i < 8; ++i) {
        const GLenum error = glGetError();
        if (error == GL_NO_ERROR) break;
        char hex[16];
        std::snprintf(hex, sizeof hex, " (0x%04x)", error);
        codes += (codes.empty() ? "" : ", ") + std::string(error_name(error)) + hex;
    }
    std::string messages;
    for (const auto &m : g_error_messages) messages += (messages.empty() ? "" : "; ") + m;
    if (g_dropped_messages > 0) messages += "; and " + std::to_string(g_dropped_messages) + " more";
    g_error_messages.clear();
    g_dropped_messages = 0;
    if (messages.empty()) return codes;
    return codes.empty() ? messages : codes + ": " + messages;
}

} // namespace atl::gl

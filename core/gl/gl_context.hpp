// OpenGL contexts the host renders with. Both make GL 4.5 core current and load the host's
// glad; plugins load their own glad through gl_get_proc_address().
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

namespace atl::gl {

class ContextError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

using ProcAddress = void (*)(void);

class Context {
public:
    virtual ~Context() = default;
    virtual ProcAddress get_proc_address(const char *name) const = 0;
    std::string version() const;  // GL_VERSION
    std::string renderer() const; // GL_RENDERER
};

// Headless context on Mesa's surfaceless EGL platform: no display, no window.
// Throws ContextError naming what is missing (libEGL, the platform extension, GL 4.5 core).
std::unique_ptr<Context> create_headless_context();

// Sets the function the host and every plugin resolve GL entry points through.
void set_current_loader(const Context *context);
ProcAddress current_proc_address(const char *name);

// Routes KHR_debug messages to the host log (errors as errors, notifications dropped) and
// keeps the error messages for take_errors().
void enable_debug_output();

// The GL errors raised since the last call, for the caller to pin on what it just ran:
// "GL_INVALID_ENUM (0x0500): <KHR_debug message>", the message only once enable_debug_output()
// was called; empty when there were none. Drains glGetError.
std::string take_errors();

} // namespace atl::gl

// The plugin's own OpenGL 4.5 functions (its glad), loaded through the host: no GL symbol is
// shared between the host and a plugin, so each plugin loads them once, in its constructor.
#ifndef ATOLL_GL_HPP
#define ATOLL_GL_HPP

#include "atoll/plugin.hpp"

#include <glad/gl.h>

namespace atl {

inline void load_gl(const Host &host) {
    if (!gladLoadGL(reinterpret_cast<GLADloadfunc>(host.gl_loader())))
        throw Error("cannot load OpenGL 4.5 functions through the host's loader: the host's context is not "
                    "current or lacks OpenGL 4.5 core",
                    ATOLL_ERROR_UNSUPPORTED);
}

} // namespace atl

#endif // ATOLL_GL_HPP

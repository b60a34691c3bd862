// A pass drawn over the opaque scene that reads the opaque depth ("scene.depth") in its shader
// and is also depth-tested against it by GL: the sky's haze, the water. Part of the installed
// SDK; header-only, GL through the including plugin's own glad.
//
// Why both: llvmpipe tests depth before the fragment shader and skips the shading of every
// pixel block that fails, where a shader's own test (fetch the depth, discard) still shades
// the whole block, so a pass that leaves most of the screen untouched (the haze over the sky)
// pays only for the pixels it shades. GL leaves sampling a texture that is attached to the
// framebuffer undefined even with depth writes off (GL 4.5, 9.3.1), so the shader samples a
// copy made at bind time, which costs far less than the shading it saves.
//
//     const GLuint depth = target_.bind(ctx, GL_LESS); // framebuffer bound, depth test on
//     glBindTextureUnit(0, depth);                     // the copy, to sample
//     ... draw ...
//     target_.unbind(ctx);
#ifndef ATOLL_DEPTH_TESTED_HPP
#define ATOLL_DEPTH_TESTED_HPP

#include "atoll/plugin.hpp"

#include <glad/gl.h>

#include <string>

namespace atl {

class DepthTestedTarget {
public:
    DepthTestedTarget() = default;
    DepthTestedTarget(const DepthTestedTarget &) = delete;
    DepthTestedTarget &operator=(const DepthTestedTarget &) = delete;
    ~DepthTestedTarget() {
        glDeleteFramebuffers(1, &fbo_);
        glDeleteTextures(1, &copy_);
    }

    // Binds a framebuffer of "scene.color" and "scene.depth" (the pass reads the depth and
    // writes the colour) with the depth test `func` on and depth writes off, and returns a copy
    // of the depth, made now, for the shader to sample.
    GLuint bind(const atl::PassContext &ctx, GLenum func) {
        const GLuint color = ctx.texture("scene.color"), depth = ctx.texture("scene.depth");
        GLint w = 0, h = 0;
        glGetTextureLevelParameteriv(depth, 0, GL_TEXTURE_WIDTH, &w);
        glGetTextureLevelParameteriv(depth, 0, GL_TEXTURE_HEIGHT, &h);
        if (!copy_ || w != w_ || h != h_) {
            glDeleteTextures(1, &copy_);
            glCreateTextures(GL_TEXTURE_2D, 1, &copy_);
            glTextureStorage2D(copy_, 1, GL_DEPTH_COMPONENT32F, w, h);
            w_ = w, h_ = h;
        }
        if (!fbo_ || color != color_ || depth != depth_) {
            glDeleteFramebuffers(1, &fbo_);
            glCreateFramebuffers(1, &fbo_);
            glNamedFramebufferTexture(fbo_, GL_COLOR_ATTACHMENT0, color, 0);
            glNamedFramebufferTexture(fbo_, GL_DEPTH_ATTACHMENT, depth, 0);
            const GLenum status = glCheckNamedFramebufferStatus(fbo_, GL_FRAMEBUFFER);
            if (status != GL_FRAMEBUFFER_COMPLETE)
                throw atl::Error("scene.color and scene.depth do not form a complete framebuffer (GL status " +
                                 std::to_string(status) +
                                 ") for a pass depth-tested against the opaque scene; "
                                 "they must share one size");
            color_ = color, depth_ = depth;
        }
        glCopyImageSubData(depth, GL_TEXTURE_2D, 0, 0, 0, 0, copy_, GL_TEXTURE_2D, 0, 0, 0, 0, w, h, 1);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(func);
        glDepthMask(GL_FALSE);
        return copy_;
    }

    // Back to the pass's own framebuffer, the depth test off and depth writes on.
    void unbind(const atl::PassContext &ctx) {
        glDepthMask(GL_TRUE);
        glDepthFunc(GL_LESS);
        glDisable(GL_DEPTH_TEST);
        glBindFramebuffer(GL_FRAMEBUFFER, ctx.framebuffer());
    }

private:
    GLuint fbo_ = 0, copy_ = 0;
    GLuint color_ = 0, depth_ = 0; // what fbo_ attaches
    GLint w_ = 0, h_ = 0;          // copy_'s size
};

} // namespace atl

#endif // ATOLL_DEPTH_TESTED_HPP

// Sky: the first pass of a scene. Fills scene.color with a horizon-to-zenith gradient seen
// through the camera, and clears scene.depth to the far plane for the passes that follow.
// Its quality knob, resolution_scale, shades the gradient at a fraction of the output size
// and upsamples it bilinearly: the sky is smooth, so most of it survives that.
#include "atoll/plugin.hpp"

#include <glad/gl.h>

#include <glm/glm.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>

namespace {

class Sky final : public atl::Plugin {
public:
    static atl::PluginInfo info() {
        return {"org.atoll.sky", "Sky", 1, 0, 0,
                "Gradient sky behind everything; clears colour and depth.", {}, {"sky"}};
    }

    explicit Sky(atl::Host &host) : Plugin(host) {
        if (!gladLoadGL(reinterpret_cast<GLADloadfunc>(host.gl_loader())))
            throw atl::Error("cannot load OpenGL functions through the host");
        zenith_ = host.add_vec3("zenith_color", ATOLL_PARAM_COLOR, {0.12f, 0.32f, 0.75f}, 0, 64,
                                "Colour straight up.");
        horizon_ = host.add_vec3("horizon_color", ATOLL_PARAM_COLOR, {0.70f, 0.82f, 0.95f}, 0, 64,
                                 "Colour at the horizon.");
        ground_ = host.add_vec3("ground_color", ATOLL_PARAM_COLOR, {0.25f, 0.22f, 0.20f}, 0, 64,
                                "Colour below the horizon.");
        sharpness_ = host.add_float("sharpness", 1.0, 0.05, 16.0,
                                    "How fast the horizon colour gives way to the zenith colour.");
        exposure_ = host.add_float("exposure", 1.0, 0.0, 64.0, "Linear scale of the result.");
        static const double k_scales[] = {0.5, 0.25, 0.125, 0.0625};
        auto d = atl::desc<atoll_param_desc>();
        d.name = "resolution_scale";
        d.type = ATOLL_PARAM_FLOAT;
        d.default_value.f = d.reference_value.f = 1.0;
        d.min = 0.0625;
        d.max = 1.0;
        d.flags = ATOLL_PARAM_QUALITY_KNOB | ATOLL_PARAM_LOG_SCALE;
        d.description = "Fraction of the output size the gradient is shaded at, then upsampled.";
        d.sweep_values = k_scales;
        d.sweep_count = sizeof k_scales / sizeof k_scales[0];
        scale_ = host.add_parameter(d);
        program_ = host.build_program({{ATOLL_STAGE_VERTEX, "shaders/fullscreen.vert"},
                                       {ATOLL_STAGE_FRAGMENT, "shaders/sky.frag"}});
        upsample_ = host.build_program({{ATOLL_STAGE_VERTEX, "shaders/fullscreen.vert"},
                                        {ATOLL_STAGE_FRAGMENT, "shaders/upsample.frag"}});
        glCreateVertexArrays(1, &vao_);
        host.add_pass({"sky.gradient", {}, {"scene.color", "scene.depth"}},
                      [this](const atl::PassContext &ctx) { draw(ctx); });
    }

    ~Sky() override {
        glDeleteFramebuffers(1, &fbo_);
        glDeleteTextures(1, &low_);
        glDeleteVertexArrays(1, &vao_);
        glDeleteProgram(upsample_);
        glDeleteProgram(program_);
    }

private:
    void draw(const atl::PassContext &ctx) {
        const atoll_camera &cam = ctx.camera();
        const glm::mat4 view = glm::make_mat4(cam.view), projection = glm::make_mat4(cam.projection);
        const glm::mat4 inverse = glm::inverse(projection * view);
        auto set3 = [&](const char *name, atl::Param p) {
            const auto v = host().get_vec3(p);
            glProgramUniform3f(program_, glGetUniformLocation(program_, name), v[0], v[1], v[2]);
        };
        glUseProgram(program_);
        glProgramUniformMatrix4fv(program_, glGetUniformLocation(program_, "u_inverse_view_projection"),
                                  1, GL_FALSE, glm::value_ptr(inverse));
        glProgramUniform3fv(program_, glGetUniformLocation(program_, "u_camera_position"), 1, cam.position);
        const double scale = host().get_float(scale_);
        const auto w = static_cast<GLsizei>(std::max(1L, std::lround(ctx.width() * scale)));
        const auto h = static_cast<GLsizei>(std::max(1L, std::lround(ctx.height() * scale)));
        const bool low = w != static_cast<GLsizei>(ctx.width()) || h != static_cast<GLsizei>(ctx.height());
        glProgramUniform2f(program_, glGetUniformLocation(program_, "u_viewport"), static_cast<float>(w),
                           static_cast<float>(h));
        set3("u_zenith", zenith_);
        set3("u_horizon", horizon_);
        set3("u_ground", ground_);
        glProgramUniform1f(program_, glGetUniformLocation(program_, "u_sharpness"),
                           static_cast<float>(host().get_float(sharpness_)));
        glProgramUniform1f(program_, glGetUniformLocation(program_, "u_exposure"),
                           static_cast<float>(host().get_float(exposure_)));
        glDisable(GL_DEPTH_TEST);
        glBindVertexArray(vao_);
        if (low) {
            resize_low(w, h);
            glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
            glViewport(0, 0, w, h);
            glDrawArrays(GL_TRIANGLES, 0, 3);
            glBindFramebuffer(GL_FRAMEBUFFER, ctx.framebuffer());
            glViewport(0, 0, static_cast<GLsizei>(ctx.width()), static_cast<GLsizei>(ctx.height()));
            glUseProgram(upsample_);
            glProgramUniform2f(upsample_, glGetUniformLocation(upsample_, "u_viewport"),
                               static_cast<float>(ctx.width()), static_cast<float>(ctx.height()));
            glBindTextureUnit(0, low_);
        }
        glClearDepth(1.0);
        glDepthMask(GL_TRUE);
        glClear(GL_DEPTH_BUFFER_BIT);
        glDrawArrays(GL_TRIANGLES, 0, 3);
        if (low) glBindTextureUnit(0, 0);
        glBindVertexArray(0);
        glUseProgram(0);
    }

    // The low-resolution target lives in the plugin, not the frame graph: its size follows a
    // parameter, and graph resources have a size fixed at registration.
    void resize_low(GLsizei w, GLsizei h) {
        if (low_ && w == low_w_ && h == low_h_) return;
        glDeleteFramebuffers(1, &fbo_);
        glDeleteTextures(1, &low_);
        glCreateTextures(GL_TEXTURE_2D, 1, &low_);
        glTextureStorage2D(low_, 1, GL_RGBA16F, w, h);
        glTextureParameteri(low_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTextureParameteri(low_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTextureParameteri(low_, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTextureParameteri(low_, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        glCreateFramebuffers(1, &fbo_);
        glNamedFramebufferTexture(fbo_, GL_COLOR_ATTACHMENT0, low_, 0);
        low_w_ = w;
        low_h_ = h;
    }

    atl::Param zenith_, horizon_, ground_, sharpness_, exposure_, scale_;
    GLuint program_ = 0, upsample_ = 0, vao_ = 0, low_ = 0, fbo_ = 0;
    GLsizei low_w_ = 0, low_h_ = 0;
};

} // namespace

ATOLL_PLUGIN(Sky)

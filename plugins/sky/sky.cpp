// Sky: the first pass of a scene. Fills scene.color with a horizon-to-zenith gradient seen
// through the camera, and clears scene.depth to the far plane for the passes that follow.
// Its quality knob, resolution_scale, shades the gradient at a fraction of the output size
// and upsamples it bilinearly: the sky is smooth, so most of it survives that.
// With a lighting plugin's light list (an optional read through the SDK's lighting contract) it
// draws a sun where the brightest directional light comes from; with haze_density > 0 a second
// pass, sky.haze, fades the opaque scene into that sky with distance (aerial perspective).
#include "atoll/depth_tested.hpp"
#include "atoll/lighting.hpp"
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
        return {"org.atoll.sky", "Sky", 1, 0, 0, "Gradient sky behind everything; clears colour and depth.", {},
                {"sky"}};
    }

    explicit Sky(atl::Host &host) : Plugin(host) {
        if (!gladLoadGL(reinterpret_cast<GLADloadfunc>(host.gl_loader())))
            throw atl::Error("cannot load OpenGL functions through the host");
        zenith_ = host.add_vec3("zenith_color", ATOLL_PARAM_COLOR, {0.12f, 0.32f, 0.75f}, 0, 64, "Colour straight up.");
        horizon_ =
            host.add_vec3("horizon_color", ATOLL_PARAM_COLOR, {0.70f, 0.82f, 0.95f}, 0, 64, "Colour at the horizon.");
        ground_ =
            host.add_vec3("ground_color", ATOLL_PARAM_COLOR, {0.25f, 0.22f, 0.20f}, 0, 64, "Colour below the horizon.");
        sharpness_ =
            host.add_float("sharpness", 1.0, 0.05, 16.0, "How fast the horizon colour gives way to the zenith colour.");
        ground_fade_ = host.add_float("ground_fade", 4.0, 0.25, 1000.0,
                                      "How fast the horizon colour gives way to the ground colour below the "
                                      "horizon, per unit of the view direction's downward component.",
                                      ATOLL_PARAM_LOG_SCALE);
        exposure_ = host.add_float("exposure", 1.0, 0.0, 64.0, "Linear scale of the result.");
        static const double k_scales[] = {0.5, 0.25, 0.125, 0.0625};
        scale_ = host.add_parameter(
            atl::quality_knob(atl::float_param("resolution_scale", 1.0, 0.0625, 1.0,
                                               "Fraction of the output size the gradient is shaded at, then upsampled.",
                                               ATOLL_PARAM_LOG_SCALE),
                              1.0, k_scales));
        sun_size_ = host.add_float("sun_size_degrees", 1.5, 0.0, 30.0,
                                   "Angular radius of the sun disc (0: no disc; the real sun's is 0.27).");
        sun_disc_ = host.add_float("sun_disc", 20.0, 0.0, 1000.0,
                                   "Radiance of the sun disc as a multiple of the light's colour * intensity.");
        sun_glow_ = host.add_float("sun_glow", 0.4, 0.0, 64.0,
                                   "Glow around the sun (in the sky and in the haze), times colour * intensity.");
        sun_glow_sharpness_ =
            host.add_float("sun_glow_sharpness", 32.0, 1.0, 1e4,
                           "Exponent of the glow's cosine falloff: larger is tighter.", ATOLL_PARAM_LOG_SCALE);
        haze_density_ = host.add_float("haze_density", 0.0, 0.0, 10.0,
                                       "Aerial perspective: haze per world unit at height 0 (0: no sky.haze pass).");
        haze_falloff_ = host.add_float("haze_height_falloff", 0.0, 0.0, 10.0,
                                       "Haze thins as exp(-falloff * height) above height 0 (0: uniform).");
        program_ = host.build_program(
            {{ATOLL_STAGE_VERTEX, "shaders/fullscreen.vert"}, {ATOLL_STAGE_FRAGMENT, "shaders/sky.frag"}});
        upsample_ = host.build_program(
            {{ATOLL_STAGE_VERTEX, "shaders/fullscreen.vert"}, {ATOLL_STAGE_FRAGMENT, "shaders/upsample.frag"}});
        glCreateVertexArrays(1, &vao_);
        // lights.data is optional: the graph runs the sky after the lighting plugin's upload when
        // one is loaded; without it the sky is the plain gradient, with no sun code compiled.
        atl::PassSpec sky{"sky.gradient", {}, {"scene.color", "scene.depth"}};
        sky.optional_reads = {"lights.data"};
        host.add_pass(sky, [this](const atl::PassContext &ctx) { draw(ctx); });
        // Reading scene.depth without writing it makes the haze a blended pass: after every depth
        // writer (the opaque scene). Its order, below the default 0, puts it before the other
        // blended passes (water): the water writes no depth, so after it the haze would fog the
        // water by the distance of the sea floor, and not at all where there is none. The water
        // fades into the horizon by itself, reflecting the sky's horizon colour at grazing angles.
        atl::PassSpec haze{"sky.haze", {"scene.color", "scene.depth"}, {"scene.color"}};
        haze.optional_reads = {"lights.data"};
        haze.order = -1;
        haze.enabled = [this] { return this->host().get_float(haze_density_) > 0.0; };
        host.add_pass(haze, [this](const atl::PassContext &ctx) { draw_haze(ctx); });
    }

    ~Sky() override {
        glDeleteProgram(haze_lit_);
        glDeleteProgram(haze_);
        glDeleteProgram(program_lit_);
        glDeleteFramebuffers(1, &fbo_);
        glDeleteTextures(1, &low_);
        glDeleteVertexArrays(1, &vao_);
        glDeleteProgram(upsample_);
        glDeleteProgram(program_);
    }

private:
    // The program for this frame: with a light list, the variant that finds and draws the sun.
    // Each is built on first use, so a scene without lights compiles none of the sun's code.
    GLuint pick(const atl::PassContext &ctx, GLuint &plain, GLuint &lit, const char *fragment) {
        const atl::lighting::Config lights = atl::lighting::features(ctx);
        const bool sun = lights.flags & atl::lighting::k_lights;
        if (sun) bindings_.bind(ctx, lights); // checks the list's layout version
        GLuint &program = sun ? lit : plain;
        if (!program)
            program = host().build_program(
                {{ATOLL_STAGE_VERTEX, "shaders/fullscreen.vert"}, {ATOLL_STAGE_FRAGMENT, fragment}},
                sun ? "#define ATOLL_LIGHTS 1\n" : "");
        return program;
    }

    // Camera, gradient and sun uniforms, shared by the sky and the haze.
    void set_sky_uniforms(GLuint program, const atl::PassContext &ctx, float viewport_w, float viewport_h) {
        const atoll_camera &cam = ctx.camera();
        const glm::mat4 view = glm::make_mat4(cam.view), projection = glm::make_mat4(cam.projection);
        const glm::mat4 inverse = glm::inverse(projection * view);
        auto set3 = [&](const char *name, atl::Param p) {
            const auto v = host().get_vec3(p);
            glProgramUniform3f(program, glGetUniformLocation(program, name), v[0], v[1], v[2]);
        };
        auto set1 = [&](const char *name, atl::Param p) {
            glProgramUniform1f(program, glGetUniformLocation(program, name), static_cast<float>(host().get_float(p)));
        };
        glProgramUniformMatrix4fv(program, glGetUniformLocation(program, "u_inverse_view_projection"), 1, GL_FALSE,
                                  glm::value_ptr(inverse));
        glProgramUniform3fv(program, glGetUniformLocation(program, "u_camera_position"), 1, cam.position);
        glProgramUniform2f(program, glGetUniformLocation(program, "u_viewport"), viewport_w, viewport_h);
        set3("u_zenith", zenith_);
        set3("u_horizon", horizon_);
        set3("u_ground", ground_);
        set1("u_sharpness", sharpness_);
        set1("u_ground_fade", ground_fade_);
        set1("u_exposure", exposure_);
        set1("u_sun_disc", sun_disc_);
        // The rim (15% of the radius, at least 0.05 degrees) keeps the disc's edge from aliasing.
        const double radius = glm::radians(host().get_float(sun_size_));
        const double rim = std::max(0.15 * radius, glm::radians(0.05));
        glProgramUniform4f(program, glGetUniformLocation(program, "u_sun_shape"), static_cast<float>(std::cos(radius)),
                           static_cast<float>(std::cos(std::min(radius + rim, glm::pi<double>()))),
                           static_cast<float>(host().get_float(sun_glow_)),
                           static_cast<float>(host().get_float(sun_glow_sharpness_)));
    }

    void draw(const atl::PassContext &ctx) {
        const GLuint program = pick(ctx, program_, program_lit_, "shaders/sky.frag");
        glUseProgram(program);
        const double scale = host().get_float(scale_);
        const auto w = static_cast<GLsizei>(std::max(1L, std::lround(ctx.width() * scale)));
        const auto h = static_cast<GLsizei>(std::max(1L, std::lround(ctx.height() * scale)));
        const bool low = w != static_cast<GLsizei>(ctx.width()) || h != static_cast<GLsizei>(ctx.height());
        set_sky_uniforms(program, ctx, static_cast<float>(w), static_cast<float>(h));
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
        bindings_.unbind();
    }

    void draw_haze(const atl::PassContext &ctx) {
        const GLuint program = pick(ctx, haze_, haze_lit_, "shaders/haze.frag");
        set_sky_uniforms(program, ctx, static_cast<float>(ctx.width()), static_cast<float>(ctx.height()));
        glProgramUniform2f(program, glGetUniformLocation(program, "u_haze"),
                           static_cast<float>(host().get_float(haze_density_)),
                           static_cast<float>(host().get_float(haze_falloff_)));
        glUseProgram(program);
        // The triangle lies at depth 1: GL_GREATER reaches only the surfaces, and the sky's pixels
        // (depth 1) are not shaded at all.
        glBindTextureUnit(0, haze_target_.bind(ctx, GL_GREATER));
        glEnable(GL_BLEND);
        // Colour: sky over surface by the haze amount; alpha (unused downstream) is kept.
        glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
        glBindVertexArray(vao_);
        glDrawArrays(GL_TRIANGLES, 0, 3);
        glBindVertexArray(0);
        glDisable(GL_BLEND);
        glBlendFunc(GL_ONE, GL_ZERO);
        haze_target_.unbind(ctx);
        glBindTextureUnit(0, 0);
        glUseProgram(0);
        bindings_.unbind();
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

    atl::Param zenith_, horizon_, ground_, sharpness_, ground_fade_, exposure_, scale_;
    atl::Param sun_size_, sun_disc_, sun_glow_, sun_glow_sharpness_, haze_density_, haze_falloff_;
    atl::lighting::Bindings bindings_;
    atl::DepthTestedTarget haze_target_;
    GLuint program_ = 0, upsample_ = 0, vao_ = 0, low_ = 0, fbo_ = 0;
    GLuint program_lit_ = 0, haze_ = 0, haze_lit_ = 0; // built on first use
    GLsizei low_w_ = 0, low_h_ = 0;
};

} // namespace

ATOLL_PLUGIN(Sky)

// Sky: the first pass of a scene. Fills scene.color with a horizon-to-zenith gradient seen
// through the camera, and clears scene.depth to the far plane for the passes that follow.
// Its quality knob, resolution_scale, shades the gradient at a fraction of the output size
// and upsamples it bilinearly: the sky is smooth, so most of it survives that.
// With a lighting plugin's light list (an optional read through the SDK's lighting contract) it
// draws a sun where the brightest directional light comes from; with haze_density > 0 a second
// pass, sky.haze, fades the opaque scene into that sky with distance (aerial perspective).
// It publishes that sky as light from the environment (atoll/environment.hpp): sky.environment
// renders it into a cube, projects it on 9 SH coefficients and prefilters it per roughness, only
// when what it depends on changes; sky.brdf computes the split-sum table once.
#include "atoll/depth_tested.hpp"
#include "atoll/environment.hpp"
#include "atoll/gl.hpp"
#include "atoll/hash.hpp"
#include "atoll/lighting.hpp"
#include "atoll/settings.hpp"

#include <glad/gl.h>

#include <glm/glm.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <vector>

namespace {

constexpr uint32_t k_brdf_size = 64;     // texels of the split-sum table each way
constexpr uint32_t k_brdf_samples = 512; // GGX samples per texel of it (computed once)
constexpr GLuint k_image_unit = 5;       // gradient.glsl's u_sky_image

class Sky final : public atl::Plugin {
public:
    static atl::PluginInfo info() {
        return {"org.atoll.sky", "Sky", 1, 0, 0, "Gradient sky behind everything; clears colour and depth.", {},
                {"sky"}};
    }

    explicit Sky(atl::Host &host) : Plugin(host), params_(host, declared()) {
        atl::load_gl(host);
        programs_["shaders/sky.frag"] = host.build_program(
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
        haze.enabled = [this] { return params_.get().haze_density > 0.0; };
        host.add_pass(haze, [this](const atl::PassContext &ctx) { draw_haze(ctx); });
        add_environment(host);
    }

    ~Sky() override {
        glDeleteSamplers(1, &nearest_);
        glDeleteFramebuffers(1, &cube_fbo_);
        glDeleteTextures(1, &radiance_);
        glDeleteProgram(sh_program_);
        glDeleteProgram(prefilter_program_);
        glDeleteTextures(1, &image_);
        for (const auto &[_, p] : programs_) glDeleteProgram(p);
        glDeleteProgram(brdf_program_);
        glDeleteFramebuffers(1, &fbo_);
        glDeleteTextures(1, &low_);
        glDeleteVertexArrays(1, &vao_);
        glDeleteProgram(upsample_);
    }

private:
    struct Params {
        std::array<float, 3> zenith_color, horizon_color, ground_color;
        double sharpness, ground_fade, exposure, resolution_scale;
        double sun_size_degrees, sun_disc, sun_glow, sun_glow_sharpness, haze_density, haze_height_falloff;
        bool environment;
        int environment_size, environment_samples;
        std::string environment_map;
    };

    // In the order the host lists them (scene files, atoll check-plugin, the sweeps).
    static std::vector<atl::Setting<Params>> declared() {
        static const double k_scales[] = {0.5, 0.25, 0.125, 0.0625};
        static const double k_sizes[] = {8, 16, 32, 64};
        static const double k_samples[] = {4, 16, 64, 256};
        return {
            atl::setting(&Params::zenith_color, atl::vec3_param("zenith_color", ATOLL_PARAM_COLOR,
                                                                {0.12f, 0.32f, 0.75f}, 0, 64, "Colour straight up.")),
            atl::setting(&Params::horizon_color,
                         atl::vec3_param("horizon_color", ATOLL_PARAM_COLOR, {0.70f, 0.82f, 0.95f}, 0, 64,
                                         "Colour at the horizon.")),
            atl::setting(&Params::ground_color,
                         atl::vec3_param("ground_color", ATOLL_PARAM_COLOR, {0.25f, 0.22f, 0.20f}, 0, 64,
                                         "Colour below the horizon.")),
            atl::setting(&Params::sharpness,
                         atl::float_param("sharpness", 1.0, 0.05, 16.0,
                                          "How fast the horizon colour gives way to the zenith colour.")),
            atl::setting(&Params::ground_fade,
                         atl::float_param("ground_fade", 4.0, 0.25, 1000.0,
                                          "How fast the horizon colour gives way to the ground colour below the "
                                          "horizon, per unit of the view direction's downward component.",
                                          ATOLL_PARAM_LOG_SCALE)),
            atl::setting(&Params::exposure,
                         atl::float_param("exposure", 1.0, 0.0, 64.0, "Linear scale of the result.")),
            atl::setting(&Params::resolution_scale,
                         atl::quality_knob(atl::float_param("resolution_scale", 1.0, 0.0625, 1.0,
                                                            "Fraction of the output size the gradient is shaded "
                                                            "at, then upsampled.",
                                                            ATOLL_PARAM_LOG_SCALE),
                                           1.0, k_scales)),
            atl::setting(&Params::sun_size_degrees,
                         atl::float_param("sun_size_degrees", 1.5, 0.0, 30.0,
                                          "Angular radius of the sun disc (0: no disc; the real sun's is 0.27).")),
            atl::setting(&Params::sun_disc,
                         atl::float_param("sun_disc", 20.0, 0.0, 1000.0,
                                          "Radiance of the sun disc as a multiple of the light's colour * "
                                          "intensity.")),
            atl::setting(&Params::sun_glow,
                         atl::float_param("sun_glow", 0.4, 0.0, 64.0,
                                          "Glow around the sun (in the sky and in the haze), times colour * "
                                          "intensity.")),
            atl::setting(&Params::sun_glow_sharpness,
                         atl::float_param("sun_glow_sharpness", 32.0, 1.0, 1e4,
                                          "Exponent of the glow's cosine falloff: larger is tighter.",
                                          ATOLL_PARAM_LOG_SCALE)),
            atl::setting(&Params::haze_density,
                         atl::float_param("haze_density", 0.0, 0.0, 10.0,
                                          "Aerial perspective: haze per world unit at height 0 (0: no sky.haze "
                                          "pass).")),
            atl::setting(&Params::haze_height_falloff,
                         atl::float_param("haze_height_falloff", 0.0, 0.0, 10.0,
                                          "Haze thins as exp(-falloff * height) above height 0 (0: uniform).")),
            atl::setting(&Params::environment,
                         atl::bool_param("environment", true,
                                         "Publish the sky as light from the environment (SH irradiance, a "
                                         "prefiltered specular cube, the split-sum table) for the lit passes that "
                                         "read it.")),
            atl::setting(&Params::environment_size,
                         atl::quality_knob(atl::int_param("environment_size", 32, 4, 1024,
                                                          "Width of the environment's cube faces (level 0 of the "
                                                          "specular cube)."),
                                           256, k_sizes)),
            atl::setting(&Params::environment_samples,
                         atl::quality_knob(atl::int_param("environment_samples", 32, 1, 4096,
                                                          "GGX samples per texel when the specular cube is "
                                                          "prefiltered."),
                                           1024, k_samples)),
            atl::setting(&Params::environment_map,
                         atl::string_param("environment_map", "",
                                           "An equirectangular HDR or EXR image (\"scene:sky.hdr\", beside the "
                                           "scene file) that replaces the gradient, in the sky and in the "
                                           "environment; \"\": the gradient.")),
        };
    }

    // The program for `fragment` with `defines`, plus SKY_IMAGE while an environment map
    // replaces the gradient (bound at k_image_unit). Each is built on first use.
    GLuint variant(const char *fragment, std::string defines) {
        if (image_) defines += "#define SKY_IMAGE 1\n";
        GLuint &program = programs_[fragment + defines];
        if (!program)
            program = host().build_program(
                {{ATOLL_STAGE_VERTEX, "shaders/fullscreen.vert"}, {ATOLL_STAGE_FRAGMENT, fragment}}, defines);
        return program;
    }

    // The program for this frame: with a light list, the variant that finds and draws the sun,
    // so a scene without lights compiles none of the sun's code.
    GLuint pick(const atl::PassContext &ctx, const char *fragment) {
        const atl::lighting::Config lights = atl::lighting::features(ctx);
        const bool sun = lights.flags & atl::lighting::k_lights;
        if (sun) bindings_.bind(ctx, lights); // checks the list's layout version
        load_image();
        return variant(fragment, sun ? "#define ATOLL_LIGHTS 1\n" : "");
    }

    // The environment map named by `environment_map`, loaded through the host's image service
    // when the name changes; none for "". Throws atl::Error naming the parameter, the file and
    // the fix.
    void load_image() {
        const std::string path = params_.get().environment_map;
        if (path == image_path_) return;
        glDeleteTextures(1, &image_);
        image_ = 0;
        image_path_.clear();
        if (path.empty()) return;
        const std::string what = "sky.environment_map '" + path + "'";
        try {
            const atl::Image im = host().load_image(path);
            if (im.channels() < 3)
                throw atl::Error("has " + std::to_string(im.channels()) +
                                 " channel(s); an environment map needs RGB: save it as RGB HDR or EXR");
            if (im.width() != 2 * im.height())
                throw atl::Error("is " + std::to_string(im.width()) + "x" + std::to_string(im.height()) +
                                 ", not an equirectangular (latitude-longitude) map twice as wide as high; export "
                                 "the panorama as equirectangular");
            // Rows of 3 or 4 floats are 4-byte aligned, as GL_UNPACK_ALIGNMENT's default expects.
            glCreateTextures(GL_TEXTURE_2D, 1, &image_);
            glTextureStorage2D(image_, 1, GL_RGB32F, static_cast<GLsizei>(im.width()),
                               static_cast<GLsizei>(im.height()));
            glTextureSubImage2D(image_, 0, 0, 0, static_cast<GLsizei>(im.width()), static_cast<GLsizei>(im.height()),
                                im.channels() == 3 ? GL_RGB : GL_RGBA, GL_FLOAT, im.pixels());
            glTextureParameteri(image_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
            glTextureParameteri(image_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
            glTextureParameteri(image_, GL_TEXTURE_WRAP_S, GL_REPEAT);
            glTextureParameteri(image_, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        } catch (const atl::Error &e) {
            glDeleteTextures(1, &image_);
            image_ = 0;
            throw atl::Error(what + ": " + e.what());
        }
        image_path_ = path;
        host().info(what + ": loaded, replacing the gradient");
    }

    void bind_image() {
        if (image_) glBindTextureUnit(k_image_unit, image_);
    }

    // The gradient's colours and shape, and the exposure (gradient.glsl).
    void set_gradient_uniforms(GLuint program, const Params &p) {
        auto set3 = [&](const char *name, const std::array<float, 3> &v) {
            glProgramUniform3f(program, glGetUniformLocation(program, name), v[0], v[1], v[2]);
        };
        auto set1 = [&](const char *name, double v) {
            glProgramUniform1f(program, glGetUniformLocation(program, name), static_cast<float>(v));
        };
        set3("u_zenith", p.zenith_color);
        set3("u_horizon", p.horizon_color);
        set3("u_ground", p.ground_color);
        set1("u_sharpness", p.sharpness);
        set1("u_ground_fade", p.ground_fade);
        set1("u_exposure", p.exposure);
    }

    // Camera, gradient and sun uniforms, shared by the sky and the haze.
    void set_sky_uniforms(GLuint program, const atl::PassContext &ctx, float viewport_w, float viewport_h) {
        const Params &p = params_.get();
        const atoll_camera &cam = ctx.camera();
        const glm::mat4 view = glm::make_mat4(cam.view), projection = glm::make_mat4(cam.projection);
        const glm::mat4 inverse = glm::inverse(projection * view);
        glProgramUniformMatrix4fv(program, glGetUniformLocation(program, "u_inverse_view_projection"), 1, GL_FALSE,
                                  glm::value_ptr(inverse));
        glProgramUniform3fv(program, glGetUniformLocation(program, "u_camera_position"), 1, cam.position);
        glProgramUniform2f(program, glGetUniformLocation(program, "u_viewport"), viewport_w, viewport_h);
        set_gradient_uniforms(program, p);
        glProgramUniform1f(program, glGetUniformLocation(program, "u_sun_disc"), static_cast<float>(p.sun_disc));
        // The rim (15% of the radius, at least 0.05 degrees) keeps the disc's edge from aliasing.
        const double radius = glm::radians(p.sun_size_degrees);
        const double rim = std::max(0.15 * radius, glm::radians(0.05));
        glProgramUniform4f(program, glGetUniformLocation(program, "u_sun_shape"), static_cast<float>(std::cos(radius)),
                           static_cast<float>(std::cos(std::min(radius + rim, glm::pi<double>()))),
                           static_cast<float>(p.sun_glow), static_cast<float>(p.sun_glow_sharpness));
    }

    void draw(const atl::PassContext &ctx) {
        const GLuint program = pick(ctx, "shaders/sky.frag");
        glUseProgram(program);
        bind_image();
        const double scale = params_.get().resolution_scale;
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
        glBindTextureUnit(k_image_unit, 0);
        glBindVertexArray(0);
        glUseProgram(0);
        bindings_.unbind();
    }

    void draw_haze(const atl::PassContext &ctx) {
        const GLuint program = pick(ctx, "shaders/haze.frag");
        set_sky_uniforms(program, ctx, static_cast<float>(ctx.width()), static_cast<float>(ctx.height()));
        const Params &p = params_.get();
        glProgramUniform2f(program, glGetUniformLocation(program, "u_haze"), static_cast<float>(p.haze_density),
                           static_cast<float>(p.haze_height_falloff));
        glUseProgram(program);
        bind_image();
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
        glBindTextureUnit(k_image_unit, 0);
        glUseProgram(0);
        bindings_.unbind();
    }

    // The environment's resources and its two passes, culled unless a lit pass reads them.
    void add_environment(atl::Host &host) {
        auto env_size = [this](std::array<uint32_t, 3> &size) {
            const auto n = static_cast<uint32_t>(params_.get().environment_size);
            size = {n, n, 0};
            return true;
        };
        atl::ResourceSpec irradiance{"environment.irradiance", ATOLL_FORMAT_BUFFER};
        irradiance.width = sizeof(atl::environment::Block);
        host.add_resource(irradiance);
        atl::ResourceSpec specular{"environment.specular", ATOLL_FORMAT_RGBA16F};
        specular.width = specular.height = 32;
        specular.flags = ATOLL_RESOURCE_PERSISTENT | ATOLL_RESOURCE_CUBE;
        specular.size = env_size;
        host.add_resource(specular);
        atl::ResourceSpec brdf{"environment.brdf", ATOLL_FORMAT_RGBA16F};
        brdf.width = brdf.height = k_brdf_size;
        brdf.flags = ATOLL_RESOURCE_PERSISTENT;
        host.add_resource(brdf);

        atl::PassSpec env{"sky.environment", {}, {"environment.irradiance", "environment.specular"}};
        env.flags = ATOLL_PASS_NO_FRAMEBUFFER;
        env.enabled = [this] { return params_.get().environment; };
        env.depends_hash = [this](const atl::PassContext &) { return environment_hash(); };
        host.add_pass(env, [this](const atl::PassContext &ctx) { prefilter(ctx); });
        // The table depends on nothing but its own constants: it runs once (and again only
        // when the host re-creates its texture).
        atl::PassSpec lut{"sky.brdf", {}, {"environment.brdf"}};
        lut.flags = ATOLL_PASS_NO_FRAMEBUFFER;
        lut.enabled = env.enabled;
        lut.depends_hash = [](const atl::PassContext &) { return uint64_t(k_brdf_samples); };
        host.add_pass(lut, [this](const atl::PassContext &ctx) { compute_brdf(ctx); });
    }

    uint64_t environment_hash() {
        const Params &p = params_.get();
        // The values the environment is rendered from, not the generation: a change of the sun
        // disc or the haze keeps the prefiltered cube.
        atl::Hash h;
        for (const auto &v : {p.zenith_color, p.horizon_color, p.ground_color}) h.add(v);
        for (double v : {p.sharpness, p.ground_fade, p.exposure}) h.add(v);
        for (int v : {p.environment_size, p.environment_samples}) h.add(int64_t(v));
        return h.add(p.environment_map).value();
    }

    // Saves the draw framebuffer and viewport the host set, for the passes that bind their own.
    struct SavedTarget {
        GLint framebuffer = 0, viewport[4] = {};
        SavedTarget() {
            glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &framebuffer);
            glGetIntegerv(GL_VIEWPORT, viewport);
        }
        ~SavedTarget() {
            glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(framebuffer));
            glViewport(viewport[0], viewport[1], viewport[2], viewport[3]);
        }
    };

    // Draws the full-screen triangle into each face of `cube`'s `level` with `program`, whose
    // uniforms u_face and u_size say which.
    void draw_faces(GLuint program, GLuint cube, GLint level, GLsizei size) {
        glUseProgram(program);
        glViewport(0, 0, size, size);
        glProgramUniform1f(program, glGetUniformLocation(program, "u_size"), static_cast<float>(size));
        const GLint face_loc = glGetUniformLocation(program, "u_face");
        for (GLint face = 0; face < 6; ++face) {
            glNamedFramebufferTextureLayer(cube_fbo_, GL_COLOR_ATTACHMENT0, cube, level, face);
            glProgramUniform1i(program, face_loc, face);
            glDrawArrays(GL_TRIANGLES, 0, 3);
        }
    }

    void prefilter(const atl::PassContext &ctx) {
        const Params &params = params_.get();
        const auto size = static_cast<GLsizei>(params.environment_size);
        const auto samples = static_cast<uint32_t>(params.environment_samples);
        GLsizei levels = 1;
        while ((size >> levels) > 0) ++levels;
        load_image();
        const GLuint radiance_program = variant("shaders/environment.frag", "");
        if (!prefilter_program_) {
            prefilter_program_ = host().build_program(
                {{ATOLL_STAGE_VERTEX, "shaders/fullscreen.vert"}, {ATOLL_STAGE_FRAGMENT, "shaders/prefilter.frag"}});
            sh_program_ = host().build_program({{ATOLL_STAGE_COMPUTE, "shaders/sh_project.comp"}});
            glCreateFramebuffers(1, &cube_fbo_);
            glCreateSamplers(1, &nearest_);
            glSamplerParameteri(nearest_, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
            glSamplerParameteri(nearest_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        }
        if (!radiance_ || radiance_size_ != size) {
            glDeleteTextures(1, &radiance_);
            glCreateTextures(GL_TEXTURE_CUBE_MAP, 1, &radiance_);
            glTextureStorage2D(radiance_, levels, GL_RGBA16F, size, size);
            glTextureParameteri(radiance_, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
            glTextureParameteri(radiance_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
            radiance_size_ = size;
        }
        // Timed from here: the programs' first build is not the prefilter's cost.
        glFinish();
        const auto start = std::chrono::steady_clock::now();
        const SavedTarget saved;
        glDisable(GL_DEPTH_TEST);
        glBindFramebuffer(GL_FRAMEBUFFER, cube_fbo_);
        glBindVertexArray(vao_);
        glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);

        // The radiance, and its mips for the prefilter's filtered importance sampling.
        set_gradient_uniforms(radiance_program, params);
        bind_image();
        draw_faces(radiance_program, radiance_, 0, size);
        glBindTextureUnit(k_image_unit, 0);
        glGenerateTextureMipmap(radiance_);

        // Level k for perceptual roughness k / (levels - 1).
        const GLuint specular = ctx.texture("environment.specular");
        const GLuint p = prefilter_program_;
        glBindTextureUnit(0, radiance_);
        glProgramUniform1f(p, glGetUniformLocation(p, "u_source_size"), static_cast<float>(size));
        glProgramUniform1ui(p, glGetUniformLocation(p, "u_samples"), samples);
        for (GLint level = 0; level < levels; ++level) {
            const float roughness = levels > 1 ? static_cast<float>(level) / static_cast<float>(levels - 1) : 0.0f;
            glProgramUniform1f(p, glGetUniformLocation(p, "u_roughness"), roughness);
            draw_faces(p, specular, level, std::max<GLsizei>(1, size >> level));
        }
        glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(saved.framebuffer));
        glNamedFramebufferTexture(cube_fbo_, GL_COLOR_ATTACHMENT0, 0, 0);

        // Irradiance: the header from here, the coefficients from the GPU's projection.
        const GLuint block = ctx.buffer("environment.irradiance");
        const atl::environment::Header header{atl::environment::k_layout_version, static_cast<uint32_t>(levels),
                                              static_cast<uint32_t>(size), samples};
        glNamedBufferSubData(block, 0, sizeof header, &header);
        glUseProgram(sh_program_);
        glProgramUniform1i(sh_program_, glGetUniformLocation(sh_program_, "u_size"), size);
        glBindSampler(0, nearest_);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, block);
        glDispatchCompute(1, 1, 1);
        glMemoryBarrier(GL_UNIFORM_BARRIER_BIT | GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, 0);
        glBindSampler(0, 0);
        glBindTextureUnit(0, 0);

        glDisable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
        glBindVertexArray(0);
        glUseProgram(0);
        glFinish(); // the time below is the GPU's too; this runs only when the environment changes
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        host().info("sky.environment: prefiltered a " + std::to_string(size) + "x" + std::to_string(size) + " cube (" +
                    std::to_string(levels) + " levels, " + std::to_string(samples) +
                    " samples a texel) and its irradiance in " + std::to_string(ms) + " ms");
    }

    void compute_brdf(const atl::PassContext &ctx) {
        if (!brdf_program_) {
            brdf_program_ = host().build_program(
                {{ATOLL_STAGE_VERTEX, "shaders/fullscreen.vert"}, {ATOLL_STAGE_FRAGMENT, "shaders/brdf_lut.frag"}});
            if (!cube_fbo_) glCreateFramebuffers(1, &cube_fbo_);
        }
        const SavedTarget saved;
        glDisable(GL_DEPTH_TEST);
        glNamedFramebufferTexture(cube_fbo_, GL_COLOR_ATTACHMENT0, ctx.texture("environment.brdf"), 0);
        glBindFramebuffer(GL_FRAMEBUFFER, cube_fbo_);
        glViewport(0, 0, k_brdf_size, k_brdf_size);
        glUseProgram(brdf_program_);
        glProgramUniform2f(brdf_program_, glGetUniformLocation(brdf_program_, "u_size"), float(k_brdf_size),
                           float(k_brdf_size));
        glProgramUniform1ui(brdf_program_, glGetUniformLocation(brdf_program_, "u_samples"), k_brdf_samples);
        glBindVertexArray(vao_);
        glDrawArrays(GL_TRIANGLES, 0, 3);
        glBindVertexArray(0);
        glUseProgram(0);
        glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(saved.framebuffer));
        glNamedFramebufferTexture(cube_fbo_, GL_COLOR_ATTACHMENT0, 0, 0);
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

    atl::Settings<Params> params_;
    GLuint prefilter_program_ = 0, sh_program_ = 0, brdf_program_ = 0; // built on first use
    std::map<std::string, GLuint> programs_;                           // variant(), built on first use
    GLuint image_ = 0;                                                 // the environment map, while one is named
    std::string image_path_;
    GLuint radiance_ = 0, cube_fbo_ = 0, nearest_ = 0;
    GLsizei radiance_size_ = 0;
    atl::lighting::Bindings bindings_;
    atl::DepthTestedTarget haze_target_;
    GLuint upsample_ = 0, vao_ = 0, low_ = 0, fbo_ = 0;
    GLsizei low_w_ = 0, low_h_ = 0;
};

} // namespace

ATOLL_PLUGIN(Sky)

// Sky: the first pass of a scene. Fills scene.color with a horizon-to-zenith gradient seen
// through the camera, and clears scene.depth to the far plane for the passes that follow.
#include "atoll/plugin.hpp"

#include <glad/gl.h>

#include <glm/glm.hpp>
#include <glm/gtc/type_ptr.hpp>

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
        program_ = host.build_program({{ATOLL_STAGE_VERTEX, "shaders/fullscreen.vert"},
                                       {ATOLL_STAGE_FRAGMENT, "shaders/sky.frag"}});
        glCreateVertexArrays(1, &vao_);
        host.add_pass({"sky.gradient", {}, {"scene.color", "scene.depth"}},
                      [this](const atl::PassContext &ctx) { draw(ctx); });
    }

    ~Sky() override {
        glDeleteVertexArrays(1, &vao_);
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
        glProgramUniform2f(program_, glGetUniformLocation(program_, "u_viewport"),
                           static_cast<float>(ctx.width()), static_cast<float>(ctx.height()));
        set3("u_zenith", zenith_);
        set3("u_horizon", horizon_);
        set3("u_ground", ground_);
        glProgramUniform1f(program_, glGetUniformLocation(program_, "u_sharpness"),
                           static_cast<float>(host().get_float(sharpness_)));
        glProgramUniform1f(program_, glGetUniformLocation(program_, "u_exposure"),
                           static_cast<float>(host().get_float(exposure_)));
        glClearDepth(1.0);
        glDepthMask(GL_TRUE);
        glClear(GL_DEPTH_BUFFER_BIT);
        glDisable(GL_DEPTH_TEST);
        glBindVertexArray(vao_);
        glDrawArrays(GL_TRIANGLES, 0, 3);
        glBindVertexArray(0);
        glUseProgram(0);
    }

    atl::Param zenith_, horizon_, ground_, sharpness_, exposure_;
    GLuint program_ = 0, vao_ = 0;
};

} // namespace

ATOLL_PLUGIN(Sky)

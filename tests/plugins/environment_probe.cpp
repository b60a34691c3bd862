// Test plugin that reads the environment contract (atoll/environment.hpp) the way a lit pass
// does, and draws one of its parts over scene.color for the tests to compare:
//   sphere      an orthographic sphere lit by the environment alone (the white furnace)
//   radiance    the specular cube at `roughness`, over an equirectangular view of directions
//   irradiance  the SH irradiance / pi, likewise
//   brdf        the split-sum table, n.v across and roughness up, one pixel per table texel at 64x64
// Without the environment it fills the frame with its fallback colour and compiles no
// environment code. Built with BAD_CUBE it declares a cube map the host must refuse.
#include "atoll/environment.hpp"
#include "atoll/plugin.hpp"

#include <glad/gl.h>

namespace {

const char *const k_modes[] = {"sphere", "radiance", "irradiance", "brdf", nullptr};

class Probe final : public atl::Plugin {
public:
    static atl::PluginInfo info() {
        return {PLUGIN_ID, "Environment probe", 1, 0, 0, "Draws the environment contract's parts for tests.", {}, {}};
    }

    explicit Probe(atl::Host &host) : Plugin(host) {
        if (!gladLoadGL(reinterpret_cast<GLADloadfunc>(host.gl_loader())))
            throw atl::Error("cannot load OpenGL functions through the host");
#ifdef BAD_CUBE
        // A cube map that is not square: the host refuses it at registration.
        atl::ResourceSpec cube{"envprobe.cube", ATOLL_FORMAT_RGBA16F};
        cube.width = 16;
        cube.height = 8;
        cube.flags = ATOLL_RESOURCE_PERSISTENT | ATOLL_RESOURCE_CUBE;
        host.add_resource(cube);
#endif
        mode_ = host.add_parameter(atl::enum_param("mode", k_modes, 0, "What to draw."));
        base_ = host.add_vec3("base_color", ATOLL_PARAM_COLOR, {1, 1, 1}, 0, 1, "Sphere's base colour.");
        metallic_ = host.add_float("metallic", 0.0, 0.0, 1.0, "Sphere's metallic.");
        roughness_ = host.add_float("roughness", 0.5, 0.0, 1.0, "Sphere's (and radiance's) roughness.");
        atl::PassSpec pass{"envprobe.draw", {"scene.color"}, {"scene.color"}};
        pass.optional_reads = atl::environment::k_optional_reads;
        host.add_pass(pass, [this](const atl::PassContext &ctx) { draw(ctx); });
        glCreateVertexArrays(1, &vao_);
    }
    ~Probe() override {
        glDeleteVertexArrays(1, &vao_);
        for (GLuint p : programs_) glDeleteProgram(p);
    }

private:
    void draw(const atl::PassContext &ctx) {
        const bool env = atl::environment::available(ctx);
        GLuint &program = programs_[env ? 1 : 0];
        if (!program)
            program = host().build_program(
                {{ATOLL_STAGE_VERTEX, "shaders/probe.vert"}, {ATOLL_STAGE_FRAGMENT, "shaders/probe.frag"}},
                atl::environment::defines(env));
        if (env) bindings_.bind(ctx);
        const auto b = host().get_vec3(base_);
        glProgramUniform1i(program, glGetUniformLocation(program, "u_mode"), static_cast<GLint>(host().get_int(mode_)));
        glProgramUniform3f(program, glGetUniformLocation(program, "u_base_color"), b[0], b[1], b[2]);
        glProgramUniform1f(program, glGetUniformLocation(program, "u_metallic"),
                           static_cast<float>(host().get_float(metallic_)));
        glProgramUniform1f(program, glGetUniformLocation(program, "u_roughness"),
                           static_cast<float>(host().get_float(roughness_)));
        glProgramUniform2f(program, glGetUniformLocation(program, "u_viewport"), static_cast<float>(ctx.width()),
                           static_cast<float>(ctx.height()));
        glDisable(GL_DEPTH_TEST);
        glUseProgram(program);
        glBindVertexArray(vao_);
        glDrawArrays(GL_TRIANGLES, 0, 3);
        glBindVertexArray(0);
        glUseProgram(0);
        if (env) bindings_.unbind();
    }

    atl::Param mode_, base_, metallic_, roughness_;
    atl::environment::Bindings bindings_;
    GLuint programs_[2] = {0, 0};
    GLuint vao_ = 0;
};

} // namespace

ATOLL_PLUGIN(Probe)

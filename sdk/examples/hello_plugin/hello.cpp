// Hello: concentric rings around the centre of the screen. One pass (creates scene.color), two
// parameters (colour, ring count), one custom panel, and its own shader.
#include "atoll/gl.hpp"
#include "atoll/settings.hpp"

#include <array>
#include <string>

namespace {

class Hello final : public atl::Plugin {
public:
    static atl::PluginInfo info() {
        return {"com.example.hello", "Hello", 1, 0, 0, "Concentric rings: the SDK's example plugin."};
    }

    explicit Hello(atl::Host &host)
        : Plugin(host),
          // Each member of Rings is a parameter, declared once here; rings_.get() reads them back.
          rings_(host, {atl::setting(&Rings::color, atl::vec3_param("color", ATOLL_PARAM_COLOR, {1.0f, 0.6f, 0.2f}, 0.0,
                                                                    16.0, "Colour of the rings.")),
                        atl::setting(&Rings::count, atl::int_param("rings", 4, 1, 64,
                                                                   "Rings from the centre to the nearest edge."))}) {
        // The plugin's own GL loader, initialised through the host (no GL symbol is shared).
        atl::load_gl(host);
        // shaders/ is relative to the plugin's resource folder; atoll/common.glsl is the SDK's.
        program_ = host.build_program(
            {{ATOLL_STAGE_VERTEX, "shaders/hello.vert"}, {ATOLL_STAGE_FRAGMENT, "shaders/hello.frag"}});
        glCreateVertexArrays(1, &vao_);
        host.add_pass({"hello.rings", {}, {"scene.color"}}, [this](const atl::PassContext &ctx) { draw(ctx); });
        // A custom panel: drawn by the viewer through the host's widget table, never ImGui.
        host.add_panel("Hello", [this](const atoll_widgets &w) {
            w.text(("rings: " + std::to_string(rings_.get().count)).c_str());
            w.checkbox("invert", &invert_);
        });
    }

    ~Hello() override {
        glDeleteVertexArrays(1, &vao_);
        glDeleteProgram(program_);
    }

private:
    void draw(const atl::PassContext &ctx) {
        const Rings &r = rings_.get();
        glProgramUniform3f(program_, glGetUniformLocation(program_, "u_color"), r.color[0], r.color[1], r.color[2]);
        glProgramUniform1f(program_, glGetUniformLocation(program_, "u_rings"), static_cast<float>(r.count));
        glProgramUniform1i(program_, glGetUniformLocation(program_, "u_invert"), invert_);
        glProgramUniform2f(program_, glGetUniformLocation(program_, "u_viewport"), static_cast<float>(ctx.width()),
                           static_cast<float>(ctx.height()));
        glDisable(GL_DEPTH_TEST);
        glUseProgram(program_);
        glBindVertexArray(vao_);
        glDrawArrays(GL_TRIANGLES, 0, 3);
        glBindVertexArray(0);
        glUseProgram(0);
    }

    struct Rings {
        std::array<float, 3> color;
        int count;
    };
    atl::Settings<Rings> rings_;
    GLuint program_ = 0, vao_ = 0;
    int invert_ = 0; // the panel's own state, not a parameter: not saved in scene files
};

} // namespace

ATOLL_PLUGIN(Hello)

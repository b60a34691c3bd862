// Builds one program from its resource folder's shaders/<SHADER>.frag at init and draws it
// over scene.color: `atoll check-plugin --shaders` on the variant whose shader uses the lighting
// contract's light type without its #include must name the include.
#include "atoll/plugin.hpp"

#include <glad/gl.h>

namespace {

class ShaderCheck final : public atl::Plugin {
public:
    static atl::PluginInfo info() { return {PLUGIN_ID, "Shader check", 1, 0, 0, "A program from its own files."}; }

    explicit ShaderCheck(atl::Host &host) : Plugin(host) {
        if (!gladLoadGL(reinterpret_cast<GLADloadfunc>(host.gl_loader())))
            throw atl::Error("cannot load OpenGL 4.5 through the host");
        program_ = host.build_program(
            {{ATOLL_STAGE_VERTEX, "shaders/triangle.vert"}, {ATOLL_STAGE_FRAGMENT, "shaders/" SHADER ".frag"}});
        glCreateVertexArrays(1, &vao_);
        host.add_pass({"shader_check.draw", {}, {"scene.color"}}, [this](const atl::PassContext &) {
            glUseProgram(program_);
            glBindVertexArray(vao_);
            glDrawArrays(GL_TRIANGLES, 0, 3);
            glBindVertexArray(0);
            glUseProgram(0);
        });
    }
    ~ShaderCheck() override {
        glDeleteVertexArrays(1, &vao_);
        glDeleteProgram(program_);
    }

private:
    GLuint program_ = 0, vao_ = 0;
};

} // namespace

ATOLL_PLUGIN(ShaderCheck)

// Tone mapping: the last stage of the post-processing chain. Reads the HDR image (post.color
// when a post effect such as depth of field wrote it, else scene.color), applies exposure in
// stops, a tone curve (none, Reinhard, an ACES fit) and the sRGB transfer, and writes
// display.color, RGBA8 already sRGB-encoded, which the host then shows as the frame's output.
#include "atoll/gl.hpp"
#include "atoll/settings.hpp"

namespace {

const char *const k_curves[] = {"none", "reinhard", "aces", nullptr};

struct Look {
    float exposure_ev;
    int curve;
};

class Tonemap final : public atl::Plugin {
public:
    static atl::PluginInfo info() {
        return {"org.atoll.tonemap",
                "Tone mapping",
                1,
                0,
                0,
                "Exposure, a tone curve and the sRGB transfer: HDR scene.color/post.color to 8-bit display.color.",
                {},
                {"tonemap"}};
    }

    explicit Tonemap(atl::Host &host)
        : Plugin(host),
          look_(host,
                {atl::setting(&Look::exposure_ev,
                              atl::float_param("exposure_ev", 0.0, -16.0, 16.0,
                                               "Exposure in stops: the HDR image is scaled by 2^exposure_ev "
                                               "before the curve.")),
                 atl::setting(&Look::curve, atl::enum_param("curve", k_curves, 2,
                                                            "Tone curve: none (clip at 1), reinhard (x / (1 + x)) "
                                                            "or aces (Narkowicz's fit of ACES)."))}) {
        atl::load_gl(host);
        program_ = host.build_program(
            {{ATOLL_STAGE_VERTEX, "atoll/fullscreen.vert"}, {ATOLL_STAGE_FRAGMENT, "shaders/tonemap.frag"}});
        glCreateVertexArrays(1, &vao_);
        host.add_resource("display.color", ATOLL_FORMAT_RGBA8);
        atl::PassSpec pass{"tonemap.display", {"scene.color"}, {"display.color"}};
        pass.optional_reads = {"post.color"};
        host.add_pass(pass, [this](const atl::PassContext &ctx) { draw(ctx); });
    }

    ~Tonemap() override {
        glDeleteVertexArrays(1, &vao_);
        glDeleteProgram(program_);
    }

private:
    void draw(const atl::PassContext &ctx) {
        const uint32_t post = ctx.texture("post.color");
        const Look &look = look_.get();
        glProgramUniform1f(program_, glGetUniformLocation(program_, "u_ev"), look.exposure_ev);
        glProgramUniform1i(program_, glGetUniformLocation(program_, "u_curve"), look.curve);
        glDisable(GL_DEPTH_TEST);
        glDisable(GL_BLEND);
        glUseProgram(program_);
        glBindTextureUnit(0, post ? post : ctx.texture("scene.color"));
        glBindVertexArray(vao_);
        glDrawArrays(GL_TRIANGLES, 0, 3);
        glBindVertexArray(0);
        glBindTextureUnit(0, 0);
        glUseProgram(0);
    }

    atl::Settings<Look> look_;
    GLuint program_ = 0, vao_ = 0;
};

} // namespace

ATOLL_PLUGIN(Tonemap)

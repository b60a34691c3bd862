// Test-only plugin for the depth-of-field tests: writes scene.color and scene.depth with
// patterns whose blur has a known answer. constant: one colour at one depth. step: the left
// half near (near_depth, orange), the right half far (far_depth, blue). special: the constant
// background with four 4x4 blocks at the bottom left holding 0, 65504, NaN and +Inf.
#include "atoll/plugin.hpp"

#include <glad/gl.h>

#include <limits>

namespace {

const char *const k_patterns[] = {"constant", "step", "special", nullptr};

class Pattern final : public atl::Plugin {
public:
    static atl::PluginInfo info() {
        return {"org.atoll.test.dof_pattern", "DOF test pattern", 1, 0, 0, "Colour and depth patterns (tests)."};
    }
    explicit Pattern(atl::Host &host) : Plugin(host) {
        if (!gladLoadGL(reinterpret_cast<GLADloadfunc>(host.gl_loader())))
            throw atl::Error("cannot load OpenGL functions through the host");
        pattern_ = host.add_parameter(atl::enum_param("pattern", k_patterns, 0, "Which pattern."));
        color_ = host.add_vec3("color", ATOLL_PARAM_COLOR, {0.25f, 0.5f, 0.75f}, 0, 65504, "The constant colour.");
        near_ = host.add_float("near_depth", 0.9, 0.0, 1.0,
                               "Window depth of the constant pattern and the step's left half.");
        far_ = host.add_float("far_depth", 0.999, 0.0, 1.0, "Window depth of the step's right half.");
        host.add_pass({"pattern.fill", {}, {"scene.color", "scene.depth"}},
                      [this](const atl::PassContext &ctx) { fill(ctx); });
    }

private:
    void rect(GLint x, GLint y, GLsizei w, GLsizei h, const float color[4], float depth) {
        glEnable(GL_SCISSOR_TEST);
        glScissor(x, y, w, h);
        glClearBufferfv(GL_COLOR, 0, color);
        glClearBufferfv(GL_DEPTH, 0, &depth);
        glDisable(GL_SCISSOR_TEST);
    }
    void fill(const atl::PassContext &ctx) {
        glDepthMask(GL_TRUE);
        const auto c = host().get_vec3(color_);
        const float base[4] = {c[0], c[1], c[2], 1.0f};
        const auto w = static_cast<GLsizei>(ctx.width()), h = static_cast<GLsizei>(ctx.height());
        const auto near_depth = static_cast<float>(host().get_float(near_)),
                   far_depth = static_cast<float>(host().get_float(far_));
        rect(0, 0, w, h, base, near_depth);
        const int64_t pattern = host().get_int(pattern_);
        if (pattern == 1) {
            const float orange[4] = {1.0f, 0.5f, 0.0f, 1.0f}, blue[4] = {0.0f, 0.25f, 1.0f, 1.0f};
            rect(0, 0, w / 2, h, orange, near_depth);
            rect(w / 2, 0, w - w / 2, h, blue, far_depth);
        } else if (pattern == 2) {
            const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
            const float values[4] = {0.0f, 65504.0f, nan, inf};
            for (int k = 0; k < 4; ++k) {
                const float v[4] = {values[k], values[k], values[k], 1.0f};
                rect(8 * k, 0, 4, 4, v, near_depth);
            }
        }
    }
    atl::Param pattern_, color_, near_, far_;
};

} // namespace

ATOLL_PLUGIN(Pattern)

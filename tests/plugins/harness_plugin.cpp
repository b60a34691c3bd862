// Test plugin for the evaluation harness: fills scene.color with one flat grey, so its error
// against the reference has a closed form, and has parameters that plant NaN, Inf and
// out-of-bound values on purpose, so tests can prove `atoll stress` catches them, and a
// brightening within a time window (`pop`), so tests can prove `atoll sweep --time-step`
// catches popping. No shaders:
// clears write the exact value (a shader's arithmetic could be "fixed" by the driver).
#include "atoll/plugin.hpp"

#include <glad/gl.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace {

class Harness final : public atl::Plugin {
public:
    static atl::PluginInfo info() {
        return {"org.atoll.test.harness",
                "Harness test plugin",
                1,
                0,
                0,
                "Flat grey quantised to `levels` steps; `poison` plants NaN.",
                {},
                {}};
    }

    explicit Harness(atl::Host &host) : Plugin(host) {
        if (!gladLoadGL(reinterpret_cast<GLADloadfunc>(host.gl_loader())))
            throw atl::Error("cannot load OpenGL functions through the host");
        static const double k_levels[] = {1, 2, 4, 8};
        auto d = atl::desc<atoll_param_desc>();
        d.name = "levels";
        d.type = ATOLL_PARAM_INT;
        d.default_value.i = d.reference_value.i = 1024;
        d.min = 1;
        d.max = 1024;
        d.flags = ATOLL_PARAM_QUALITY_KNOB;
        d.description = "Steps the grey is rounded to: round(value * levels) / levels.";
        d.sweep_values = k_levels;
        d.sweep_count = 4;
        levels_ = host.add_parameter(d);
        value_ = host.add_float("value", 0.3, 0.0, 1.0, "The grey before rounding.");
        gain_ = host.add_float("gain", 1.0, 0.0, 1e6, "Scales the result; 1e5 does not fit RGBA16F.");
        poison_ = host.add_bool("poison", false, "Writes NaN into the 4x4 pixels at the bottom left.");
        pop_ = host.add_float("pop", 0.0, 0.0, 1.0,
                              "Added to the grey before rounding in frames timed within [pop_start, pop_end).");
        pop_start_ = host.add_float("pop_start", 0.0, -1e6, 1e6, "Start of the time window of `pop`, seconds.");
        pop_end_ = host.add_float("pop_end", 0.0, -1e6, 1e6, "End of the time window of `pop`, seconds.");
        host.add_pass({"harness.fill", {}, {"scene.color"}}, [this](const atl::PassContext &ctx) { fill(ctx); });
    }

private:
    void fill(const atl::PassContext &ctx) {
        const double levels = static_cast<double>(host().get_int(levels_));
        const double t = ctx.time();
        const double pop =
            t >= host().get_float(pop_start_) && t < host().get_float(pop_end_) ? host().get_float(pop_) : 0;
        const auto grey = static_cast<float>(std::round((host().get_float(value_) + pop) * levels) / levels *
                                             host().get_float(gain_));
        const float color[4] = {grey, grey, grey, 1.0f};
        glClearBufferfv(GL_COLOR, 0, color);
        if (host().get_bool(poison_)) {
            const float nan = std::numeric_limits<float>::quiet_NaN();
            const float poison[4] = {nan, nan, nan, 1.0f};
            glEnable(GL_SCISSOR_TEST);
            glScissor(0, 0, std::min<GLsizei>(4, ctx.width()), std::min<GLsizei>(4, ctx.height()));
            glClearBufferfv(GL_COLOR, 0, poison);
            glDisable(GL_SCISSOR_TEST);
        }
    }

    atl::Param levels_, value_, gain_, poison_, pop_, pop_start_, pop_end_;
};

} // namespace

ATOLL_PLUGIN(Harness)

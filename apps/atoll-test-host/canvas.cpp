// The test host's canvas: a plugin linked into the test host library that creates scene.color
// and scene.depth, cleared, for a plugin under test that only draws onto the scene (terrain,
// water, models). Written against the SDK like any plugin; the host's own GL loader is already
// initialised in this library, so it loads none of its own.
#define ATOLL_PLUGIN_ENTRY_NAME atoll_testhost_canvas_negotiate
#include "canvas.hpp"

#include "atoll/plugin.hpp"

#include <glad/gl.h>

namespace {

class Canvas final : public atl::Plugin {
public:
    static atl::PluginInfo info() {
        return {atl::testhost::k_canvas_id,
                "Test host canvas",
                1,
                0,
                0,
                "Creates scene.color and scene.depth, cleared, when no plugin under test does."};
    }

    explicit Canvas(atl::Host &host) : Plugin(host) {
        color_ = host.add_bool("color", true, "Create scene.color (cleared to opaque black).");
        depth_ = host.add_bool("depth", true, "Create scene.depth (cleared to the far plane, 1).");
        atl::PassSpec color{"canvas.color", {}, {"scene.color"}};
        color.enabled = [this] { return this->host().get_bool(color_); };
        host.add_pass(color, [](const atl::PassContext &) {
            const float black[4] = {0.0f, 0.0f, 0.0f, 1.0f};
            glClearBufferfv(GL_COLOR, 0, black);
        });
        atl::PassSpec depth{"canvas.depth", {}, {"scene.depth"}};
        depth.enabled = [this] { return this->host().get_bool(depth_); };
        host.add_pass(depth, [](const atl::PassContext &) {
            const float far = 1.0f;
            glClearBufferfv(GL_DEPTH, 0, &far);
        });
    }

private:
    atl::Param color_, depth_;
};

} // namespace

ATOLL_PLUGIN(Canvas)

namespace atl::testhost {
plugin::StaticPlugin canvas_plugin() { return {k_canvas_id, &atoll_testhost_canvas_negotiate}; }
} // namespace atl::testhost

// Markers: any number of coloured squares on the screen. One entity kind ("marker") with its
// own parameters, so a scene lists as many as it wants by name, and one pass that creates
// scene.color and draws them. The SDK's entity example.
#include "atoll/gl.hpp"
#include "atoll/settings.hpp"

#include <array>
#include <cmath>
#include <cstdint>

namespace {

class Markers final : public atl::Plugin {
public:
    static atl::PluginInfo info() {
        return {"com.example.markers", "Markers", 1, 0, 0, "Coloured squares, one per marker entity."};
    }

    explicit Markers(atl::Host &host)
        : Plugin(host),
          // One value for the whole plugin: an ordinary parameter.
          look_(host, {atl::setting(&Look::background, atl::vec3_param("background", ATOLL_PARAM_COLOR, {0, 0, 0}, 0,
                                                                       16, "Colour between the markers."))}),
          // What a scene has any number of: an entity kind, and the parameters each one has.
          markers_(host, "marker", 256, "A filled square on the screen.",
                   {atl::setting(&Square::x,
                                 atl::float_param("x", 0.5, 0, 1, "Centre: 0 at the left edge, 1 at the right.")),
                    atl::setting(&Square::y,
                                 atl::float_param("y", 0.5, 0, 1, "Centre: 0 at the top edge, 1 at the bottom.")),
                    atl::setting(&Square::size, atl::int_param("size", 16, 1, 4096, "Edge length in pixels.")),
                    atl::setting(&Square::color,
                                 atl::vec3_param("color", ATOLL_PARAM_COLOR, {1, 1, 1}, 0, 16, "Fill colour."))}) {
        atl::load_gl(host);
        host.add_pass({"markers.draw", {}, {"scene.color"}}, [this](const atl::PassContext &ctx) { draw(ctx); });
    }

private:
    struct Look {
        std::array<float, 3> background;
    };
    struct Square {
        double x, y;
        int64_t size;
        std::array<float, 3> color;
    };

    void draw(const atl::PassContext &ctx) {
        const auto &bg = look_.get().background;
        glClearColor(bg[0], bg[1], bg[2], 1.0f);
        glClear(GL_COLOR_BUFFER_BIT);
        // A scissored clear fills a square with no shader at all.
        glEnable(GL_SCISSOR_TEST);
        // The markers as they are this frame: read again only after one was added, removed,
        // renamed or edited.
        for (const auto &marker : markers_.get()) {
            const Square &s = marker.value;
            const auto half = static_cast<GLint>(s.size / 2);
            const auto cx = static_cast<GLint>(std::lround(s.x * ctx.width()));
            const auto cy = static_cast<GLint>(std::lround((1.0 - s.y) * ctx.height())); // GL rows run upwards
            glScissor(cx - half, cy - half, static_cast<GLsizei>(s.size), static_cast<GLsizei>(s.size));
            glClearColor(s.color[0], s.color[1], s.color[2], 1.0f);
            glClear(GL_COLOR_BUFFER_BIT);
        }
        glDisable(GL_SCISSOR_TEST); // as the passes after this one expect it
    }

    atl::Settings<Look> look_;
    atl::Entities<Square> markers_;
};

} // namespace

ATOLL_PLUGIN(Markers)

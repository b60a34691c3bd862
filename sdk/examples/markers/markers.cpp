// Markers: any number of coloured squares on the screen. One entity kind ("marker") with its
// own parameters, so a scene lists as many as it wants by name, and one pass that creates
// scene.color and draws them. The SDK's entity example.
#include "atoll/plugin.hpp"

#include <glad/gl.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

namespace {

class Markers final : public atl::Plugin {
public:
    static atl::PluginInfo info() {
        return {"com.example.markers", "Markers", 1, 0, 0, "Coloured squares, one per marker entity."};
    }

    explicit Markers(atl::Host &host) : Plugin(host) {
        if (!gladLoadGL(reinterpret_cast<GLADloadfunc>(host.gl_loader())))
            throw atl::Error("cannot load OpenGL 4.5 through the host");
        // One value for the whole plugin: an ordinary parameter.
        background_ = host.add_vec3("background", ATOLL_PARAM_COLOR, {0, 0, 0}, 0, 16, "Colour between the markers.");
        // What a scene has any number of: an entity kind, and the parameters each one has.
        marker_ = host.add_entity_kind("marker", 256, "A filled square on the screen.");
        x_ = host.add_entity_parameter(marker_,
                                       atl::float_param("x", 0.5, 0, 1, "Centre: 0 at the left edge, 1 at the right."));
        y_ = host.add_entity_parameter(marker_,
                                       atl::float_param("y", 0.5, 0, 1, "Centre: 0 at the top edge, 1 at the bottom."));
        size_ = host.add_entity_parameter(marker_, atl::int_param("size", 16, 1, 4096, "Edge length in pixels."));
        color_ = host.add_entity_parameter(
            marker_, atl::vec3_param("color", ATOLL_PARAM_COLOR, {1, 1, 1}, 0, 16, "Fill colour."));
        host.add_pass({"markers.draw", {}, {"scene.color"}}, [this](const atl::PassContext &ctx) { draw(ctx); });
    }

private:
    struct Square {
        double x, y;
        int64_t size;
        std::array<float, 3> color;
    };

    // Reading entities is cheap, but what is derived from them is kept until the kind's
    // generation moves: it does whenever a marker is added, removed, renamed, moved or edited.
    const std::vector<Square> &squares() {
        const uint64_t generation = host().entities_generation(marker_);
        if (generation_ != generation) {
            squares_.clear();
            for (const atl::Entity &m : host().entities(marker_))
                squares_.push_back({m.get_float(x_), m.get_float(y_), m.get_int(size_), m.get_vec3(color_)});
            generation_ = generation;
        }
        return squares_;
    }

    void draw(const atl::PassContext &ctx) {
        const auto bg = host().get_vec3(background_);
        glClearColor(bg[0], bg[1], bg[2], 1.0f);
        glClear(GL_COLOR_BUFFER_BIT);
        // A scissored clear fills a square with no shader at all.
        glEnable(GL_SCISSOR_TEST);
        for (const Square &s : squares()) {
            const auto half = static_cast<GLint>(s.size / 2);
            const auto cx = static_cast<GLint>(std::lround(s.x * ctx.width()));
            const auto cy = static_cast<GLint>(std::lround((1.0 - s.y) * ctx.height())); // GL rows run upwards
            glScissor(cx - half, cy - half, static_cast<GLsizei>(s.size), static_cast<GLsizei>(s.size));
            glClearColor(s.color[0], s.color[1], s.color[2], 1.0f);
            glClear(GL_COLOR_BUFFER_BIT);
        }
        glDisable(GL_SCISSOR_TEST); // as the passes after this one expect it
    }

    atl::Param background_, x_, y_, size_, color_;
    atl::EntityKind marker_;
    std::vector<Square> squares_;
    std::optional<uint64_t> generation_; // empty until the first frame reads the markers
};

} // namespace

ATOLL_PLUGIN(Markers)

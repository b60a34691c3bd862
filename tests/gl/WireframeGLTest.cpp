// The wireframe view (RenderSettings::wireframe, the viewer's checkbox): every pass flagged
// ATOLL_PASS_GEOMETRY draws its surfaces as lines, every other pass (the sky, full-screen
// shading, post-processing) still fills. For each geometry plugin alone in its own scene,
// wireframe must change most of what it covers and leave a large part of the frame as it was.
// Taking the flag off any one plugin's pass fails its case.
#include "gl_test_support.hpp"

#include "image/image.hpp"
#include "scene/scene_file.hpp"

#include <glad/gl.h>

#include <algorithm>
#include <cmath>

using namespace atl::test;

namespace {

const char *const k_geometry[] = {"terrain", "tessellation", "primitives", "models", "water"};

// The scene with `plugin` the only geometry plugin left on (or none, when `plugin_on` is false),
// so what the wireframe view changes is that plugin's own doing.
atl::image::Image render(const std::string &scene_file, const std::string &plugin, bool plugin_on, bool wireframe) {
    atl::host::Engine host(isolated_options({plugin_dir()}));
    const auto scene = atl::scene::load_scene_file((source_dir() / "scenes" / scene_file).string());
    host.apply_scene(scene);
    for (const char *other : k_geometry)
        if (host.is_loaded(other) && (other != plugin || !plugin_on)) host.set_enabled(other, false);
    host.settings().width = 160;
    host.settings().height = 90;
    host.settings().wireframe = wireframe;
    host.render_frame(scene.time, 0);
    return host.read_resource(host.output_resource());
}

// Pixels whose colour differs by more than 2/255 in a channel.
std::vector<bool> differ(const atl::image::Image &a, const atl::image::Image &b) {
    std::vector<bool> out(a.pixels.size() / 4);
    for (size_t i = 0; i < out.size(); ++i)
        for (int c = 0; c < 3; ++c)
            out[i] = out[i] || std::abs(a.pixels[4 * i + c] - b.pixels[4 * i + c]) > 2.0f / 255.0f;
    return out;
}

} // namespace

TEST(WireframeGLTest, EveryGeometryPluginDrawsLinesAndTheRestStillFills) {
    const std::pair<const char *, const char *> cases[] = {{"terrain.json", "terrain"},
                                                           {"tessellation.json", "tessellation"},
                                                           {"lighting.json", "primitives"},
                                                           {"models.json", "models"},
                                                           {"water.json", "water"}};
    for (const auto &[scene, plugin] : cases) {
        const auto solid = render(scene, plugin, true, false), wire = render(scene, plugin, true, true);
        // Where the plugin draws: what changes when it is switched off.
        const auto footprint = differ(solid, render(scene, plugin, false, false));
        const auto changed = differ(solid, wire);
        size_t drawn = 0, drawn_changed = 0, all_changed = 0;
        for (size_t i = 0; i < footprint.size(); ++i) {
            drawn += footprint[i];
            drawn_changed += footprint[i] && changed[i];
            all_changed += changed[i];
        }
        ASSERT_GT(drawn, footprint.size() / 100) << scene << ": " << plugin << " draws almost nothing";
        // Its surfaces become lines: most of what it covered shows what lies behind.
        EXPECT_GT(drawn_changed, drawn / 4) << scene << ": " << drawn_changed << " of the " << drawn << " pixels "
                                            << plugin << " draws changed in wireframe";
        // What is not geometry (the sky at least) is drawn filled as before: were the full-screen
        // passes drawn as lines too, nearly every pixel would change.
        EXPECT_LT(all_changed, footprint.size() * 19 / 20) << scene << ": " << all_changed << " pixels changed";
    }
}

TEST(WireframeGLTest, TheFrameEndsInFillMode) {
    atl::host::Engine host(isolated_options({plugin_dir()}));
    host.apply_scene(atl::scene::load_scene_file((source_dir() / "scenes/models.json").string()));
    host.settings().width = 32;
    host.settings().height = 18;
    host.settings().wireframe = true;
    host.render_frame(0.0, 0);
    GLint mode[2] = {};
    glGetIntegerv(GL_POLYGON_MODE, mode);
    EXPECT_EQ(mode[0], GL_FILL); // what draws after the frame (the viewer's GUI) is not in lines
}

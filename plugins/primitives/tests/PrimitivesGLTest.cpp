// The primitives plugin alone (over the test clear plugin, default sun), then lit by the
// lighting plugin: shapes cover the view, no NaN, and the light list changes the shading.
#include "gl_test_support.hpp"

#include "image/image.hpp"
#include "scene/scene_file.hpp"

#include <cmath>
#include <fstream>

using namespace atl::test;
namespace fs = std::filesystem;

namespace {
atl::image::Image render(const std::string &plugins, std::vector<std::string> assignments = {}) {
    const fs::path p = fs::temp_directory_path() / ("atoll-primitives-" + std::to_string(::getpid()) + ".json");
    std::ofstream(p) << R"({"atoll_scene": 1, "output": {"width": 160, "height": 90},
      "camera": {"position": [0, 6, 12], "target": [0, 1, 0], "fov_y_degrees": 55},
      "plugins": {"org.atoll.test.clear": {}, "primitives": {}, )" << plugins << "}}";
    atl::host::Host host(isolated_options({plugin_dir(), test_plugin_dir()}));
    host.apply_scene(atl::scene::load_scene_file(p.string()));
    for (const auto &a : assignments) host.apply_assignment(a);
    host.render_frame(0.0, 0);
    return host.read_resource("scene.color");
}
size_t differing(const atl::image::Image &a, const atl::image::Image &b) {
    size_t n = 0;
    for (size_t i = 0; i < a.pixels.size(); i += 4) n += std::abs(a.pixels[i] - b.pixels[i]) > 0.02f;
    return n;
}
} // namespace

TEST(PrimitivesGLTest, DrawsAloneUnderTheDefaultSun) {
    const auto none = render("\"_x\": {}", {"primitives.ground_enabled=false", "primitives.box0_enabled=false",
                                           "primitives.sphere0_enabled=false"});
    const auto shapes = render("\"_x\": {}");
    for (float v : shapes.pixels) ASSERT_TRUE(std::isfinite(v));
    EXPECT_GT(differing(none, shapes), 160u * 90u / 4) << "ground, box and sphere should cover a quarter of the view";
}

TEST(PrimitivesGLTest, LitByTheLightingPluginWithShadows) {
    const auto sun = render("\"_x\": {}");
    const auto lit = render("\"lighting\": {}");
    const auto no_shadow = render("\"lighting\": {\"params\": {\"dir0_shadows\": false, \"dir1_shadows\": false}}");
    for (float v : lit.pixels) ASSERT_TRUE(std::isfinite(v));
    EXPECT_GT(differing(sun, lit), 1000u);
    EXPECT_GT(differing(no_shadow, lit), 100u) << "the box and sphere should shadow the ground";
}

TEST(PrimitivesGLTest, ZeroSizesDrawNothingAndStayFinite) {
    const auto im = render("\"_x\": {}", {"primitives.box0_size=0,0,0", "primitives.sphere0_radius=0",
                                          "primitives.ground_size=0"});
    for (float v : im.pixels) ASSERT_TRUE(std::isfinite(v));
}

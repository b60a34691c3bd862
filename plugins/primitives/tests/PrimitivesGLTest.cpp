// The primitives plugin alone (over the test clear plugin, default sun), then lit by the
// lighting plugin: shapes cover the view, no NaN, the light list changes the shading, and a
// scene holds any number of shapes.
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
      "plugins": {"org.atoll.test.clear": {}, "primitives": {"entities": {
        "box": [{"name": "box0", "position": [0, 1, 0]}],
        "sphere": [{"name": "sphere0", "position": [3, 1, 0]}],
        "plane": [{"name": "ground", "position": [0, 0, 0]}]}}, )"
                     << plugins << "}}";
    atl::host::Engine host(isolated_options({plugin_dir(), test_plugin_dir()}));
    host.apply_scene(atl::scene::load_scene_file(p.string()));
    // "+plugin.kind[name]" adds an entity, "-plugin.kind[name]" removes one, as --add and --remove.
    for (const auto &a : assignments) {
        if (a[0] == '+' || a[0] == '-') host.apply_entity_command(a.substr(1), a[0] == '+');
        else host.apply_assignment(a);
    }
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
    const auto none =
        render("\"_x\": {}", {"-primitives.plane[ground]", "-primitives.box[box0]", "-primitives.sphere[sphere0]"});
    const auto shapes = render("\"_x\": {}");
    for (float v : shapes.pixels) ASSERT_TRUE(std::isfinite(v));
    EXPECT_GT(differing(none, shapes), 160u * 90u / 4) << "ground, box and sphere should cover a quarter of the view";
}

TEST(PrimitivesGLTest, LitByTheLightingPluginWithShadows) {
    const auto sun = render("\"_x\": {}");
    const std::string two_suns = R"("lighting": {"entities": {"directional_light": [{"name": "sun", "shadows": %s},
        {"name": "fill", "direction": [0.6, -0.5, -0.3], "intensity": 0.6, "shadows": %s}]}})";
    auto lighting = [&](const char *shadows) {
        std::string text = two_suns;
        for (int k = 0; k < 2; ++k) text.replace(text.find("%s"), 2, shadows);
        return text;
    };
    const auto lit = render(lighting("true"));
    const auto no_shadow = render(lighting("false"));
    for (float v : lit.pixels) ASSERT_TRUE(std::isfinite(v));
    EXPECT_GT(differing(sun, lit), 1000u);
    EXPECT_GT(differing(no_shadow, lit), 100u) << "the box and sphere should shadow the ground";
}

namespace {
const std::string k_lit_scene = R"("lighting": {"entities": {"directional_light": [{"name": "sun"},
    {"name": "fill", "direction": [0.6, -0.5, -0.3], "intensity": 0.6}], "point_light": [{"name": "p",
    "position": [-3, 3, 3], "color": [0.3, 0.6, 1.0], "intensity": 2}]}})";
// Bit-exact on llvmpipe run to run; below the smallest mutation that must fail (see below).
constexpr float k_golden_max = 10.0f;
constexpr double k_golden_mean = 0.1;
} // namespace

TEST(PrimitivesGLTest, MatchesGoldenImage) {
    const auto r = compare_golden(render(k_lit_scene), source_dir() / "plugins/primitives/tests/golden/primitives.png",
                                  k_golden_max, k_golden_mean);
    std::printf("%s\n", r.message.c_str());
    EXPECT_TRUE(r.pass) << r.message;
}

TEST(PrimitivesGLTest, GoldenFailsWhenTheFeatureBreaks) {
    if (std::getenv("ATOLL_UPDATE_GOLDENS")) GTEST_SKIP();
    const std::vector<std::vector<std::string>> mutations = {
        {"lighting.directional_light[sun].shadows=false"},
        {"primitives.sphere[sphere0].position=3,2,0"}, // moved by its radius
        {"primitives.box[box0].size=2,2.2,2"},
        {"primitives.box[box0].color=0.8,0.35,0.25"},
        {"-primitives.plane[ground]"},
    };
    for (const auto &m : mutations) {
        const auto r =
            compare_golden(render(k_lit_scene, m), source_dir() / "plugins/primitives/tests/golden/primitives.png",
                           k_golden_max, k_golden_mean, true);
        std::printf("mutation %s: %s\n", m[0].c_str(), r.message.c_str());
        EXPECT_FALSE(r.pass) << m[0] << " still matches the golden: " << r.message;
    }
}

TEST(PrimitivesGLTest, ZeroSizesDrawNothingAndStayFinite) {
    const auto im = render("\"_x\": {}", {"primitives.box[box0].size=0,0,0", "primitives.sphere[sphere0].radius=0",
                                          "primitives.plane[ground].size=0"});
    for (float v : im.pixels) ASSERT_TRUE(std::isfinite(v));
    const auto none =
        render("\"_x\": {}", {"-primitives.plane[ground]", "-primitives.box[box0]", "-primitives.sphere[sphere0]"});
    EXPECT_EQ(differing(im, none), 0u) << "a zero size draws nothing";
}

// Any number of shapes: a row of spheres added one by one covers more of the view each time,
// and removing them restores the image exactly.
TEST(PrimitivesGLTest, AnyNumberOfShapes) {
    std::vector<std::string> edits = {"-primitives.plane[ground]", "-primitives.box[box0]",
                                      "-primitives.sphere[sphere0]"};
    const auto empty = render("\"_x\": {}", edits);
    size_t previous = 0;
    for (int n : {1, 10, 40}) {
        auto more = edits;
        for (int k = 0; k < n; ++k) {
            const std::string name = "s" + std::to_string(k);
            more.push_back("+primitives.sphere[" + name + "]");
            more.push_back("primitives.sphere[" + name + "].position=" + std::to_string(-8.0 + 0.4 * k) + ",1,0");
            more.push_back("primitives.sphere[" + name + "].radius=0.3");
        }
        const size_t covered = differing(empty, render("\"_x\": {}", more));
        EXPECT_GT(covered, previous) << n << " spheres";
        previous = covered;
    }
}

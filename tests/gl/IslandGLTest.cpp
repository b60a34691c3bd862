// scenes/island.json with every plugin composed (sky with its sun and haze, tessellated terrain and quad, four lights
// with shadows, three glTF models, water, depth of field, tone mapping) at its low preset, 320x180:
// against its golden, and each part switched off or changed must fail that comparison.
#include "gl_test_support.hpp"

#include "image/image.hpp"
#include "scene/scene_file.hpp"

#include <cstdio>
#include <cstdlib>

using namespace atl::test;

namespace {

// "-plugin" switches a plugin off; anything else is a --set assignment.
atl::image::Image render_island(const std::vector<std::string> &changes, std::string *output = nullptr) {
    atl::host::Engine host(isolated_options({plugin_dir()}));
    const auto scene = atl::scene::load_scene_file((source_dir() / "scenes/island.json").string());
    host.apply_scene(scene);
    host.apply_preset(scene, "low");
    host.settings().width = 320;
    host.settings().height = 180;
    for (const auto &c : changes) {
        if (c.starts_with("-")) host.set_enabled(c.substr(1), false);
        else host.apply_assignment(c);
    }
    host.render_frame(0.0, 0);
    if (output) *output = host.output_resource();
    return host.read_resource(host.output_resource());
}

const auto k_golden = source_dir() / "tests/golden/island_low.png";
// Repeated renders on llvmpipe are identical; the margin absorbs rasterisation moving by a pixel
// at an edge between llvmpipe versions, far below what each mutation below changes.
constexpr float k_max = 12.0f;
constexpr double k_mean = 0.1;

} // namespace

TEST(IslandGLTest, MatchesGoldenImage) {
    std::string output;
    const auto r = compare_golden(render_island({}, &output), k_golden, k_max, k_mean);
    EXPECT_TRUE(r.pass) << r.message;
    EXPECT_EQ(output, "display.color"); // the tone-mapped, sRGB-encoded end of the chain
}

TEST(IslandGLTest, GoldenFailsWhenAPartBreaks) {
    if (std::getenv("ATOLL_UPDATE_GOLDENS")) GTEST_SKIP();
    const std::vector<std::string> mutations = {
        "-dof",
        "-water",
        "-tessellation", // the terrain's full grid and no quad
        "-tonemap",
        "lighting.directional_light[sun].shadows=false",
        "lighting.spot_light[beach].enabled=false",
        "models.model[fox].position=3,4.3,8",
        "water.level=0.7", // the shore line moves
        "tonemap.curve=reinhard",
        "dof.resolution=full",
        "lighting.shadow_map_size=1024",                  // the low preset's 512
        "sky.haze_density=0",                             // haze off: the sky.haze pass is left out
        "lighting.directional_light[fill].shadows=false", // the second shadow-casting sun
        "terrain.sand_level=0.12",                        // the beach under the water line
        "sky.environment=false",                          // no environment: the water reflects its own gradient
        "models.brdf=false",                              // the models' Blinn-Phong instead of the BRDF
    };
    for (const auto &m : mutations) {
        const auto r = compare_golden(render_island({m}), k_golden, k_max, k_mean, true);
        std::printf("mutation %s: %s\n", m.c_str(), r.message.c_str());
        EXPECT_FALSE(r.pass) << m << " still matches the golden: " << r.message;
    }
}

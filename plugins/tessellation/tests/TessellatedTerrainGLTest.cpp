// The terrain's tessellated variant, driven only by the SDK contract (tessellation.policy):
// it is drawn when the tessellation plugin is loaded, closed (no crack pixels) in every metric
// and partition mode, culled per patch outside the view, and drawn into shadow maps with the
// very factors the camera's view gets (the depth phase generates the same primitives); under
// the integer partition its geomorphing keeps level switches from popping; flat patches are
// drawn as single quads.
#include "gl_test_support.hpp"

#include "image/image.hpp"
#include "metrics/image_metrics.hpp"
#include "scene/scene_file.hpp"

#include <glad/gl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

using namespace atl::test;
namespace fs = std::filesystem;

namespace {

// Straight down onto the 64 x 64 terrain from 25 units: it covers the whole view.
const char *const k_top = R"({"position": [0, 25, 0.01], "target": [0, 0, 0], "fov_y_degrees": 55})";
// Far enough that the whole terrain is inside the view and the sun's shadow volume.
const char *const k_whole = R"({"position": [0, 70, 75], "target": [0, 0, 0], "fov_y_degrees": 55, "far": 500})";
const char *const k_sun =
    R"(, "lighting": {"entities": {"directional_light": [{"name": "sun", "direction": [0.5, -0.55, 0.65]}]},
    "params": {"shadow_center": [0, 3, 0], "shadow_radius": 40}})";

// terrain.draw shades deferred: one full-screen triangle after the surface's own primitives.
constexpr uint64_t k_resolve = 1;

struct Frame {
    atl::image::Image image;
    uint64_t primitives = 0;
    std::vector<fs::path> terrain_shaders;
};

// tessellation: whether the tessellation plugin is in the scene (listed before the lighting
// plugin, so its policy exists before the shadow pass runs).
Frame render(const std::string &camera, bool tessellation, const std::string &lighting = "",
             std::vector<std::string> assignments = {}, int width = 160, int height = 90) {
    const fs::path p = fs::temp_directory_path() / ("atoll-tess-terrain-" + std::to_string(::getpid()) + ".json");
    std::ofstream(p)
        << R"({"atoll_scene": 1, "output": {"width": )" << width << R"(, "height": )" << height << R"(}, "camera": )"
        << camera
        << R"(, "plugins": {"org.atoll.test.clear": {}, "terrain": {"params": {"mesh_resolution": 129, "tess_patches": 8}})"
        << (tessellation ? R"(, "tessellation": {"params": {"quad": false, "near": 10, "far": 80, "max_level": 16}})"
                         : "")
        << lighting << "}}";
    atl::host::Engine host(isolated_options({plugin_dir(), test_plugin_dir()}));
    host.apply_scene(atl::scene::load_scene_file(p.string()));
    for (const auto &a : assignments) host.apply_assignment(a);
    GLuint query = 0;
    glGenQueries(1, &query);
    glBeginQuery(GL_PRIMITIVES_GENERATED, query);
    host.render_frame(0.0, 0);
    glEndQuery(GL_PRIMITIVES_GENERATED);
    Frame f;
    glGetQueryObjectui64v(query, GL_QUERY_RESULT, &f.primitives);
    glDeleteQueries(1, &query);
    f.image = host.read_resource("scene.color");
    f.terrain_shaders = host.shader_files("org.atoll.terrain");
    return f;
}

bool built_tessellation(const Frame &f) {
    for (const auto &s : f.terrain_shaders)
        if (s.extension() == ".tesc") return true;
    return false;
}

size_t background_pixels(const atl::image::Image &im) {
    // The test clear plugin's flat colour, as scene.color holds it.
    static const auto clear = [] {
        const fs::path p = fs::temp_directory_path() / ("atoll-tess-clear-" + std::to_string(::getpid()) + ".json");
        std::ofstream(p)
            << R"({"atoll_scene": 1, "output": {"width": 1, "height": 1}, "plugins": {"org.atoll.test.clear": {}}})";
        atl::host::Engine host(isolated_options({plugin_dir(), test_plugin_dir()}));
        host.apply_scene(atl::scene::load_scene_file(p.string()));
        host.render_frame(0.0, 0);
        return host.read_resource("scene.color");
    }();
    size_t n = 0;
    for (size_t i = 0; i + 3 < im.pixels.size(); i += 4)
        n += im.pixels[i] == clear.pixels[0] && im.pixels[i + 1] == clear.pixels[1] &&
             im.pixels[i + 2] == clear.pixels[2];
    return n;
}

size_t differing(const atl::image::Image &a, const atl::image::Image &b, float tolerance) {
    size_t n = 0;
    for (size_t i = 0; i < a.pixels.size(); i += 4)
        n += std::abs(a.pixels[i] - b.pixels[i]) > tolerance ||
             std::abs(a.pixels[i + 1] - b.pixels[i + 1]) > tolerance ||
             std::abs(a.pixels[i + 2] - b.pixels[i + 2]) > tolerance;
    return n;
}

} // namespace

TEST(TessellatedTerrainGLTest, TessellatesOnlyWhenThePolicyExists) {
    const auto plain = render(k_whole, false);
    const auto tess = render(k_whole, true);
    EXPECT_FALSE(built_tessellation(plain)) << "no tessellation shader without the tessellation plugin";
    EXPECT_TRUE(built_tessellation(tess));
    EXPECT_EQ(plain.primitives, 2u * 128u * 128u + k_resolve) << "the plain 129 x 129 grid";
    EXPECT_NE(tess.primitives, plain.primitives);
    for (float v : tess.image.pixels) ASSERT_TRUE(std::isfinite(v));
    // Same heightmap, same normals, same shading: the images agree except along silhouettes.
    EXPECT_LT(differing(plain.image, tess.image, 0.05f), 160u * 90u / 20);
    EXPECT_EQ(background_pixels(tess.image), background_pixels(plain.image)) << "the same footprint";
}

TEST(TessellatedTerrainGLTest, UniformLevelCountsAndCulling) {
    // The whole terrain in view: 8 x 8 patches at level 16 under equal spacing.
    const std::vector<std::string> uniform = {"tessellation.metric=uniform", "tessellation.partition=integer",
                                              "terrain.flat_patches=false"};
    const auto all = render(k_whole, true, "", uniform);
    EXPECT_EQ(all.primitives, 2u * 16u * 16u * 64u + k_resolve);
    // From above only the middle of the terrain is in view: the rest is culled in the control stage.
    const auto top = render(k_top, true, "", uniform);
    EXPECT_LT(top.primitives, all.primitives);
    EXPECT_EQ(background_pixels(top.image), 0u);
}

TEST(TessellatedTerrainGLTest, NoCrackPixelsInAnyMetricOrPartitionMode) {
    for (const char *metric : {"uniform", "distance", "screen"})
        for (const char *partition : {"integer", "fractional_even", "fractional_odd"}) {
            const auto f = render(k_top, true, "",
                                  {std::string("tessellation.metric=") + metric,
                                   std::string("tessellation.partition=") + partition, "tessellation.target_pixels=4",
                                   "tessellation.near=20", "tessellation.far=40"},
                                  320, 180);
            EXPECT_EQ(background_pixels(f.image), 0u) << metric << " " << partition;
        }
}

// A patch whose heights are all equal, out to where its normals read (two texels), is drawn as
// one quad (terrain.flat_patches): a 129 x 129 heightmap, flat but for a bump on texels 56..71
// in x and z, which only the 2 x 2 middle patches of 8 x 8 see (16 texels a patch; the terrain
// widens each patch's reach to its 8 x 8 texel tiles). Under the uniform level 16 the 52 flat
// patches with flat neighbours on every side are 2 triangles each, the 8 beside the bump keep
// the 16 segments of the edge they share with it (no T-junction, no crack), and the image is
// the same, shadows included.
TEST(TessellatedTerrainGLTest, FlatPatchesAreOneQuadAndLookTheSame) {
    atl::image::Image hm;
    hm.width = hm.height = 129;
    hm.pixels.assign(size_t(129) * 129 * 4, 1.0f);
    for (uint32_t z = 0; z < 129; ++z)
        for (uint32_t x = 0; x < 129; ++x) {
            const bool bump = x >= 56 && x <= 71 && z >= 56 && z <= 71;
            const float v = bump ? 0.6f * std::sin(0.2f * float(x - 55)) * std::sin(0.2f * float(z - 55)) : 0.0f;
            float *p = hm.at(x, z);
            p[0] = p[1] = p[2] = std::max(v, 0.0f);
        }
    atl::image::write_image((fs::temp_directory_path() / "atoll-tess-flat.png").string(), hm);
    std::vector<std::string> set = {"terrain.heightmap=atoll-tess-flat.png", "terrain.height_scale=12",
                                    "tessellation.metric=uniform", "tessellation.partition=integer"};
    const auto merged = render(k_whole, true, "", set);
    set.push_back("terrain.flat_patches=false");
    const auto full = render(k_whole, true, "", set);
    EXPECT_EQ(full.primitives, 2u * 16u * 16u * 64u + k_resolve);
    const uint64_t bump = 4 * 2 * 16 * 16, flat = 52 * 2;
    EXPECT_GE(merged.primitives, bump + flat + 8 * 16 + k_resolve) << "a triangle on each shared segment";
    EXPECT_LE(merged.primitives, bump + flat + 8 * 2 * 16 + k_resolve);
    std::printf("primitives: %llu with flat patches merged, %llu without\n",
                static_cast<unsigned long long>(merged.primitives), static_cast<unsigned long long>(full.primitives));
    EXPECT_EQ(differing(merged.image, full.image, 1e-3f), 0u);
    EXPECT_EQ(background_pixels(merged.image), background_pixels(full.image)) << "no cracks";
    // Lit, with the flat patches merged in the shadow map too: the bump's shadow falls the same.
    const auto lit_merged = render(k_whole, true, k_sun, {set.begin(), set.end() - 1});
    const auto lit_full = render(k_whole, true, k_sun, set);
    EXPECT_EQ(differing(lit_merged.image, lit_full.image, 1e-3f), 0u);
    EXPECT_GT(differing(lit_full.image, full.image, 0.05f), 160u * 90u / 20) << "the sun lights the view";
    fs::remove(fs::temp_directory_path() / "atoll-tess-flat.png");
}

// The shadow pass draws the depth phase with the policy's camera driving the factors: with
// nothing culled (the whole terrain inside the view and the sun's volume) it generates exactly
// the triangles the colour pass does, for the adaptive metrics too.
TEST(TessellatedTerrainGLTest, ShadowMapsUseTheSameTessellation) {
    for (const char *metric : {"distance", "screen"}) {
        const std::vector<std::string> set = {std::string("tessellation.metric=") + metric,
                                              "tessellation.target_pixels=6"};
        const auto unlit = render(k_whole, true, "", set);
        const auto lit = render(k_whole, true, k_sun, set);
        EXPECT_EQ(lit.primitives - k_resolve, 2 * (unlit.primitives - k_resolve))
            << metric << ": colour + one shadow map";
        for (float v : lit.image.pixels) ASSERT_TRUE(std::isfinite(v));
    }
    // And the shadows look like the plain terrain's (no acne from mismatched surfaces).
    const auto plain = render(k_whole, false, k_sun, {}, 320, 180);
    const auto tess = render(k_whole, true, k_sun, {"tessellation.metric=uniform"}, 320, 180);
    EXPECT_LT(differing(plain.image, tess.image, 0.08f), 320u * 180u / 50);
}

TEST(TessellatedTerrainGLTest, WireframeViewOfBothVariants) {
    for (bool tessellation : {false, true}) {
        const auto solid = render(k_top, tessellation, "", {"terrain.mesh_resolution=33"});
        const auto wire = render(k_top, tessellation, "", {"terrain.mesh_resolution=33", "terrain.wireframe=true"});
        EXPECT_EQ(solid.primitives, wire.primitives);
        EXPECT_EQ(background_pixels(solid.image), 0u);
        EXPECT_GT(background_pixels(wire.image), 160u * 90u / 10) << (tessellation ? "tessellated" : "plain");
    }
}

// Geomorphing (the terrain's lod_morph, plugins/terrain/shaders/morph.glsl) on the terrain's
// fly-through (plugins/terrain/sweep/flythrough.json: 4 x 4 patches under the integer partition,
// the camera flying in): with the morph off, patches switch level at once and the largest change
// between two consecutive frames is a pop; morphed, no frame stands out that far above the
// motion itself.
TEST(TessellatedTerrainGLTest, GeomorphingRemovesTheLevelPops) {
    auto largest_step = [](const char *morph) {
        atl::host::Engine host(isolated_options({plugin_dir(), test_plugin_dir()}));
        host.apply_scene(
            atl::scene::load_scene_file((source_dir() / "plugins/terrain/sweep/flythrough.json").string()));
        host.settings().width = 160, host.settings().height = 90;
        host.settings().output = "scene.color";
        host.apply_assignment(std::string("terrain.lod_morph=") + morph);
        atl::image::Image previous;
        double largest = 0;
        for (int k = 0; k <= 16; ++k) {
            host.render_frame(0.5 + 0.02 * k, uint64_t(k));
            auto frame = host.read_resource("scene.color");
            if (k > 0) largest = std::max(largest, atl::metrics::rmse(frame, previous));
            previous = std::move(frame);
        }
        return largest;
    };
    const double popping = largest_step("0"), morphed = largest_step("0.3");
    std::printf("largest RMSE between consecutive frames: %.5f without the morph, %.5f with it\n", popping, morphed);
    EXPECT_LT(morphed, 0.8 * popping);
}

// The tessellated terrain follows the main camera (ATOLL_DRAWABLE_FOLLOWS_VIEW), not the time:
// with the camera standing still its shadow map is kept while time advances, and a camera move
// renders it again.
TEST(TessellatedTerrainGLTest, ShadowMapIsKeptWhileTheCameraStandsStill) {
    const fs::path p = fs::temp_directory_path() / ("atoll-tess-still-" + std::to_string(::getpid()) + ".json");
    std::ofstream(p) << R"({"atoll_scene": 1, "output": {"width": 160, "height": 90}, "camera": )" << k_whole
                     << R"(, "plugins": {"org.atoll.test.clear": {}, "terrain": {"params": {"mesh_resolution": 129,
                     "tess_patches": 8}}, "tessellation": {"params": {"quad": false, "metric": "screen"}})"
                     << k_sun << "}}";
    atl::host::Engine host(isolated_options({plugin_dir(), test_plugin_dir()}));
    host.apply_scene(atl::scene::load_scene_file(p.string()));
    auto sun_map = [](const atl::host::FrameStats &s) -> const atl::host::PassTiming & {
        for (const auto &t : s.passes)
            if (t.name == "lighting.shadow[sun]") return t;
        throw std::runtime_error("no pass lighting.shadow[sun] in the frame");
    };
    uint64_t frame = 0;
    EXPECT_FALSE(sun_map(host.render_frame(0.0, frame++)).skipped) << "the first frame renders it";
    for (int k = 1; k <= 3; ++k)
        EXPECT_TRUE(sun_map(host.render_frame(k / 30.0, frame++)).skipped)
            << "frame " << k << ": the camera stands still";
    host.settings().camera.position[0] += 2.0f;
    EXPECT_FALSE(sun_map(host.render_frame(4 / 30.0, frame++)).skipped) << "the camera moved";
    EXPECT_TRUE(sun_map(host.render_frame(5 / 30.0, frame++)).skipped) << "and stands still again";
}

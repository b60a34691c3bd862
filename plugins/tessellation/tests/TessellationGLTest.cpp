// The tessellation plugin alone over the test clear plugin: primitives generated
// (GL_PRIMITIVES_GENERATED around the frame) against counts derived on the CPU from the same
// GLSL, crack pixels (the clear colour showing through the closed quad) for every metric and
// partition mode, the stability cases, and golden images with the mutations that must fail them.
#include "gl_test_support.hpp"

#include "atoll/tessellation.hpp"
#include "image/image.hpp"
#include "scene/scene_file.hpp"

#include <glad/gl.h>

#include <cmath>
#include <fstream>

using namespace atl::test;
namespace fs = std::filesystem;
namespace tess = atl::tessellation;

namespace {

// Straight down (nearly) onto the 40 x 40 quad from 12 units: the quad covers the whole view,
// so any pixel of the clear colour is a hole.
const char *const k_top = R"({"position": [0, 12, 0.01], "target": [0, 0, 0], "fov_y_degrees": 55})";
const char *const k_oblique = R"({"position": [0, 9, 26], "target": [0, 0, 0], "fov_y_degrees": 55})";

struct Frame {
    atl::image::Image image;
    uint64_t primitives = 0;
};

Frame render(const std::string &camera, std::vector<std::string> assignments = {}, const std::string &extra = "",
             int width = 160, int height = 90) {
    const fs::path p = fs::temp_directory_path() / ("atoll-tessellation-" + std::to_string(::getpid()) + ".json");
    std::ofstream(p)
        << R"({"atoll_scene": 1, "output": {"width": )" << width << R"(, "height": )" << height << R"(}, "camera": )"
        << camera << R"(, "plugins": {"org.atoll.test.clear": {}, "tessellation": {"params": {"near": 10, "far": 40}})"
        << extra << "}}";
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
    return f;
}

// Pixels holding exactly the test clear plugin's colour (the background).
size_t background_pixels(const atl::image::Image &im) {
    static const auto clear = render(k_top, {"tessellation.quad=false"}, "", 1, 1).image; // one flat colour
    size_t n = 0;
    for (size_t i = 0; i + 3 < im.pixels.size(); i += 4) {
        const bool hole = im.pixels[i] == clear.pixels[0] && im.pixels[i + 1] == clear.pixels[1] &&
                          im.pixels[i + 2] == clear.pixels[2];
        if (hole && std::getenv("TESS_DEBUG"))
            std::printf("hole at %zu, %zu\n", (i / 4) % im.width, (i / 4) / im.width);
        n += hole;
    }
    return n;
}

bool finite(const atl::image::Image &im) {
    for (float v : im.pixels)
        if (!std::isfinite(v)) return false;
    return true;
}

// Triangles the quad-domain primitive generator makes under equal_spacing (OpenGL 4.5,
// 11.2.2.1): levels round up to whole numbers; an inner level of 1 counts as 2 unless every
// level is 1 (two triangles); an inner grid of (i0 - 2) x (i1 - 2) quads, and a ring whose four
// sides each hold as many triangles as segments on the outer edge and on the inner one.
uint64_t integer_triangles(const float outer[4], float inner0, float inner1) {
    const double e0 = std::ceil(outer[0]), e1 = std::ceil(outer[1]), e2 = std::ceil(outer[2]), e3 = std::ceil(outer[3]);
    double i0 = std::ceil(inner0), i1 = std::ceil(inner1);
    if (e0 == 1 && e1 == 1 && e2 == 1 && e3 == 1 && i0 == 1 && i1 == 1) return 2;
    i0 = std::max(i0, 2.0), i1 = std::max(i1, 2.0);
    return uint64_t(2 * (i0 - 2) * (i1 - 2) + e0 + e2 + 2 * (i1 - 2) + e1 + e3 + 2 * (i0 - 2));
}

// The flat quad (bump_height 0) of `patches` a side and `size`, centred at the origin, under
// the distance metric seen from `eye`: the triangles the GPU should generate, from the same
// GLSL functions the control stage runs.
uint64_t expected_distance_triangles(int patches, float size, glm::vec3 eye, float near_d, float far_d, float lo,
                                     float hi) {
    tess::PolicyData p{};
    p.header = glm::uvec4(tess::k_layout_version, tess::k_distance, tess::k_integer, 0u);
    p.levels = glm::vec4(lo, hi, 64.0f, 0.0f);
    p.distance = glm::vec4(near_d, far_d, 0.0f, 0.0f);
    p.eye = glm::vec4(eye, 0.0f);
    auto corner = [&](int i, int j) {
        const glm::vec2 uv = glm::vec2(float(i), float(j)) / float(patches);
        return glm::vec3((uv.x - 0.5f) * size, 0.0f, (uv.y - 0.5f) * size);
    };
    uint64_t total = 0;
    for (int j = 0; j < patches; ++j)
        for (int i = 0; i < patches; ++i) {
            const glm::vec3 c0 = corner(i, j), c1 = corner(i + 1, j), c2 = corner(i + 1, j + 1), c3 = corner(i, j + 1);
            const float outer[4] = {
                atl::glsl::atoll_tess_edge_level(p, c0, c3), atl::glsl::atoll_tess_edge_level(p, c0, c1),
                atl::glsl::atoll_tess_edge_level(p, c1, c2), atl::glsl::atoll_tess_edge_level(p, c3, c2)};
            const glm::vec2 mid = glm::vec2(float(i) + 0.5f, float(j) + 0.5f) / float(patches);
            const glm::vec3 center((mid.x - 0.5f) * size, 0.0f, (mid.y - 0.5f) * size);
            total += integer_triangles(outer, atl::glsl::atoll_tess_inside_level(p, center, outer[1], outer[3]),
                                       atl::glsl::atoll_tess_inside_level(p, center, outer[0], outer[2]));
        }
    return total;
}

} // namespace

TEST(TessellationGLTest, UniformLevelsGenerateTwoLSquaredTrianglesAPatch) {
    for (int level : {1, 2, 3, 8, 17, 64}) {
        const auto f = render(k_top, {"tessellation.metric=uniform", "tessellation.partition=integer",
                                      "tessellation.cull=false", "tessellation.max_level=" + std::to_string(level)});
        EXPECT_EQ(f.primitives, uint64_t(2 * level * level * 64)) << "level " << level << ", 8 x 8 patches";
    }
}

TEST(TessellationGLTest, DistanceMetricCountsMatchTheCpuAtKnownCameras) {
    struct Case {
        glm::vec3 eye;
        float near_d, far_d;
    } cases[] = {{{0, 12, 0.01f}, 10, 40},
                 {{0, 9, 26}, 10, 40},
                 {{-15, 3, -15}, 5, 30},
                 {{0, 1e6f, 0}, 10, 40},
                 {{0, 12, 0.01f}, 20, 20}};
    for (const auto &c : cases) {
        char camera[200];
        std::snprintf(camera, sizeof camera,
                      R"({"position": [%g, %g, %g], "target": [0, 0, 0.5], "up": [0, 0, -1], "far": 2e6})", c.eye.x,
                      c.eye.y, c.eye.z);
        const auto f = render(camera, {"tessellation.partition=integer", "tessellation.cull=false",
                                       "tessellation.bump_height=0", "tessellation.near=" + std::to_string(c.near_d),
                                       "tessellation.far=" + std::to_string(c.far_d), "tessellation.max_level=24"});
        const uint64_t expected = expected_distance_triangles(8, 40.0f, c.eye, c.near_d, c.far_d, 1.0f, 24.0f);
        EXPECT_EQ(f.primitives, expected) << "eye " << c.eye.x << "," << c.eye.y << "," << c.eye.z;
    }
}

TEST(TessellationGLTest, NoCrackPixelsInAnyMetricOrPartitionMode) {
    for (const char *metric : {"uniform", "distance", "screen", "deviation"})
        for (const char *partition : {"integer", "fractional_even", "fractional_odd"})
            for (const char *target : {"3", "20"}) {
                const auto f = render(k_top,
                                      {std::string("tessellation.metric=") + metric,
                                       std::string("tessellation.partition=") + partition,
                                       std::string("tessellation.target_pixels=") + target,
                                       "tessellation.max_level=" + std::string(target[0] == '3' ? "13" : "64")},
                                      "", 320, 180);
                ASSERT_TRUE(finite(f.image));
                EXPECT_GT(f.primitives, 0u);
                EXPECT_EQ(background_pixels(f.image), 0u) << metric << " " << partition << " target " << target;
            }
}

// The issue's stability cases: each still renders the whole quad (no patch dropped, no hole,
// no NaN). A dropped patch would show as fewer than 2 triangles for it, or as background.
TEST(TessellationGLTest, StabilityCasesRenderAClosedSurface) {
    const std::vector<std::vector<std::string>> cases = {
        {"tessellation.near=20", "tessellation.far=20"},                      // near == far
        {"tessellation.near=40", "tessellation.far=10"},                      // near > far
        {"tessellation.near=0", "tessellation.far=0"},                        // both 0
        {"tessellation.metric=screen", "tessellation.target_pixels=0.001"},   // factors over GL's maximum
        {"tessellation.metric=screen", "tessellation.target_pixels=1000000"}, // factors below 1
        {"tessellation.min_level=30", "tessellation.max_level=2"},            // min above max
        {"tessellation.bump_height=1000000", "tessellation.metric=screen"},   // huge displacement
    };
    for (const auto &c : cases) {
        auto all = c;
        all.push_back("tessellation.cull=false"); // every patch counted
        const auto f = render(k_top, all, "", 320, 180);
        ASSERT_TRUE(finite(f.image)) << c[0];
        EXPECT_GE(f.primitives, 2u * 64u) << c[0];
        if (c[0] != "tessellation.bump_height=1000000") {
            EXPECT_EQ(background_pixels(f.image), 0u) << c[0] << " " << c.back();
        }
    }
}

TEST(TessellationGLTest, CameraInsideAPatchAndFarAwayKeepEveryPatch) {
    // d = 0: the eye on an edge's midpoint and on a corner (the quad's corners sit 5 apart).
    for (const char *camera :
         {R"({"position": [2.5, 0, 0], "target": [2.5, -1, 0.5]})",
          R"({"position": [0, 0, 0], "target": [0, -1, 0.5]})",
          R"({"position": [0, 1000000, 0.01], "target": [0, 0, 0], "up": [0, 0, -1], "far": 2e6})"})
        for (const char *metric : {"distance", "screen"}) {
            const auto f = render(camera, {std::string("tessellation.metric=") + metric, "tessellation.cull=false",
                                           "tessellation.bump_height=0"});
            ASSERT_TRUE(finite(f.image)) << camera;
            EXPECT_GE(f.primitives, 2u * 64u) << camera << " " << metric;
        }
}

TEST(TessellationGLTest, ZeroAreaPatchesGiveTheMinimumLevelAndStayFinite) {
    const auto f =
        render(k_top, {"tessellation.quad_size=0", "tessellation.bump_height=0", "tessellation.metric=screen",
                       "tessellation.cull=false", "tessellation.partition=integer"});
    ASSERT_TRUE(finite(f.image));
    EXPECT_EQ(f.primitives, 2u * 64u) << "zero-length edges: level 1, two triangles a patch, none dropped";
}

TEST(TessellationGLTest, CullingDropsOnlyPatchesOutsideTheView) {
    const std::vector<std::string> base = {"tessellation.metric=uniform", "tessellation.partition=integer",
                                           "tessellation.max_level=4"};
    auto culled = base, kept = base;
    culled.push_back("tessellation.cull=true");
    kept.push_back("tessellation.cull=false");
    const auto a = render(k_oblique, culled), b = render(k_oblique, kept);
    const auto top = render(k_top, culled);
    EXPECT_LT(a.primitives, b.primitives) << "the oblique view leaves some patches out";
    EXPECT_EQ(background_pixels(top.image), 0u);
    size_t differ = 0;
    for (size_t i = 0; i < a.image.pixels.size(); ++i) differ += a.image.pixels[i] != b.image.pixels[i];
    EXPECT_EQ(differ, 0u) << "culling must not change the image";
}

TEST(TessellationGLTest, AdaptiveMetricsGenerateFewerTrianglesThanTheMaximumLevel) {
    const auto uniform = render(k_oblique, {"tessellation.metric=uniform"});
    const auto distance = render(k_oblique, {"tessellation.metric=distance"});
    const auto screen = render(k_oblique, {"tessellation.metric=screen"});
    EXPECT_LT(distance.primitives, uniform.primitives / 2);
    EXPECT_LT(screen.primitives, uniform.primitives / 2);
}

TEST(TessellationGLTest, WireframeShowsTheTriangles) {
    const auto solid = render(k_oblique, {"tessellation.metric=uniform", "tessellation.max_level=4"});
    const auto wire =
        render(k_oblique, {"tessellation.metric=uniform", "tessellation.max_level=4", "tessellation.wireframe=true"});
    EXPECT_EQ(solid.primitives, wire.primitives);
    const size_t bg_solid = background_pixels(solid.image), bg_wire = background_pixels(wire.image);
    EXPECT_GT(bg_wire, bg_solid + 1000) << "lines leave the background visible between them";
}

namespace {
const std::string k_lit =
    R"(, "lighting": {"entities": {"directional_light": [{"name": "sun", "direction": [0.5, -0.55, 0.65]},
    {"name": "fill", "direction": [0.7, -0.45, -0.25], "intensity": 0.5, "shadows": false}]},
    "params": {"shadow_center": [0, 0, 0], "shadow_radius": 30}})";
// Bit-exact on llvmpipe run to run; below the smallest mutation that must fail (see below).
constexpr float k_golden_max = 10.0f;
constexpr double k_golden_mean = 0.1;
const fs::path k_lit_golden = "plugins/tessellation/tests/golden/tessellation_lit.png";
const fs::path k_wire_golden = "plugins/tessellation/tests/golden/tessellation_wireframe.png";
} // namespace

TEST(TessellationGLTest, MatchesGoldenImages) {
    const auto lit = compare_golden(render(k_oblique, {}, k_lit, 320, 180).image, source_dir() / k_lit_golden,
                                    k_golden_max, k_golden_mean);
    std::printf("%s\n", lit.message.c_str());
    EXPECT_TRUE(lit.pass) << lit.message;
    const auto wire = compare_golden(
        render(k_oblique, {"tessellation.wireframe=true", "tessellation.max_level=12"}, "", 320, 180).image,
        source_dir() / k_wire_golden, k_golden_max, k_golden_mean);
    std::printf("%s\n", wire.message.c_str());
    EXPECT_TRUE(wire.pass) << wire.message;
}

TEST(TessellationGLTest, GoldensFailWhenTheFeatureBreaks) {
    if (std::getenv("ATOLL_UPDATE_GOLDENS")) GTEST_SKIP();
    const std::vector<std::string> lit_mutations = {
        "lighting.directional_light[sun].shadows=false",
        "tessellation.max_level=4", // coarser everywhere: the bumps' silhouettes change
        "tessellation.bump_height=1.7",
        "tessellation.quad_center=0,0.3,0",
    };
    for (const auto &m : lit_mutations) {
        const auto r = compare_golden(render(k_oblique, {m}, k_lit, 320, 180).image, source_dir() / k_lit_golden,
                                      k_golden_max, k_golden_mean, true);
        std::printf("lit mutation %s: %s\n", m.c_str(), r.message.c_str());
        EXPECT_FALSE(r.pass) << m << " still matches the golden: " << r.message;
    }
    const std::vector<std::string> wire_mutations = {
        "tessellation.partition=integer", "tessellation.partition=fractional_even",
        "tessellation.metric=screen",     "tessellation.metric=uniform",
        "tessellation.near=12",           "tessellation.far=35",
        "tessellation.min_level=2",
    };
    for (const auto &m : wire_mutations) {
        const auto r = compare_golden(
            render(k_oblique, {"tessellation.wireframe=true", "tessellation.max_level=12", m}, "", 320, 180).image,
            source_dir() / k_wire_golden, k_golden_max, k_golden_mean, true);
        std::printf("wireframe mutation %s: %s\n", m.c_str(), r.message.c_str());
        EXPECT_FALSE(r.pass) << m << " still matches the golden: " << r.message;
    }
}

// Without the tessellation plugin no tessellation shader is compiled: the lighting plugin's
// scene here, and the terrain's (its tessellated variant exists but stays unbuilt).
TEST(TessellationGLTest, NoTessellationShaderWithoutThePlugin) {
    const fs::path p = fs::temp_directory_path() / ("atoll-tess-absent-" + std::to_string(::getpid()) + ".json");
    std::ofstream(p) << R"({"atoll_scene": 1, "output": {"width": 64, "height": 36},
      "camera": {"position": [0, 22, 58], "target": [0, 2, 0]},
      "plugins": {"org.atoll.test.clear": {}, "terrain": {"params": {"mesh_resolution": 65}})"
                     << k_lit << "}}";
    atl::host::Engine host(isolated_options({plugin_dir(), test_plugin_dir()}));
    host.apply_scene(atl::scene::load_scene_file(p.string()));
    host.render_frame(0.0, 0);
    host.render_frame(0.1, 1);
    for (const char *plugin : {"org.atoll.terrain", "org.atoll.lighting"})
        for (const auto &f : host.shader_files(plugin))
            EXPECT_TRUE(f.extension() != ".tesc" && f.extension() != ".tese") << plugin << " built " << f;
}

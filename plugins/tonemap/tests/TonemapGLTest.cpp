// The tone mapper on llvmpipe: it agrees with the CPU compile of its GLSL, maps 0, half max,
// Inf and NaN to displayable values, reads post.color when a post effect wrote it, becomes the
// frame's output (display.color), and matches a golden image of a lit scene.
#include "gl_test_support.hpp"

#include "atoll/glsl.hpp"
#define ATOLL_FN inline
namespace atl::glsl {
#include "tonemap.glsl"
}
#undef ATOLL_FN

#include "image/image.hpp"
#include "scene/scene_file.hpp"

#include <fstream>
#include <sstream>
#include <unistd.h>

using namespace atl::test;
namespace fs = std::filesystem;

namespace {
struct Frame {
    atl::image::Image image;
    std::string output;
    atl::host::FrameStats stats;
};
Frame render(const std::vector<std::string> &plugins, const std::vector<std::string> &assignments) {
    atl::host::Engine host(isolated_options({plugin_dir(), test_plugin_dir()}));
    host.load_plugins(plugins);
    host.settings().width = 32;
    host.settings().height = 16;
    for (const auto &a : assignments) host.apply_assignment(a);
    Frame f;
    f.stats = host.render_frame(0.0, 0);
    f.image = host.read_resource("");
    f.output = host.output_resource();
    return f;
}
// The harness plugin's flat grey: round(value * 1024) / 1024 * gain.
Frame flat(float value, float gain, const std::vector<std::string> &tonemap) {
    std::vector<std::string> a = {"org.atoll.test.harness.value=" + std::to_string(value),
                                  "org.atoll.test.harness.gain=" + std::to_string(gain)};
    a.insert(a.end(), tonemap.begin(), tonemap.end());
    return render({"org.atoll.test.harness", "tonemap"}, a);
}
float byte(float v) { return std::round(v * 255.0f) / 255.0f; }
const char *const k_curve_names[] = {"none", "reinhard", "aces"};
} // namespace

TEST(TonemapGLTest, LlvmpipeAgreesWithTheCpuCurves) {
    for (int curve = 0; curve < 3; ++curve) {
        for (float ev : {-2.0f, 0.0f, 3.0f}) {
            for (float v : {0.0f, 0.125f, 0.5f, 1.0f}) {
                const float gain = 4.0f;
                const auto f = flat(v, gain,
                                    {std::string("tonemap.curve=") + k_curve_names[curve],
                                     "tonemap.exposure_ev=" + std::to_string(ev)});
                ASSERT_EQ(f.output, "display.color");
                ASSERT_TRUE(f.image.display_encoded);
                const float expected = atl::glsl::tonemap_display(atl::glsl::vec3(v * gain), ev, curve).x;
                EXPECT_NEAR(f.image.pixels[0], byte(expected), 1.01f / 255.0f)
                    << k_curve_names[curve] << " ev " << ev << " input " << v * gain;
            }
        }
    }
}

// 0, 65504 (half max), Inf (a value that overflows RGBA16F) and NaN, for every curve: black,
// white, white, black; never NaN.
TEST(TonemapGLTest, ZeroHalfMaxInfinityAndNaN) {
    for (const char *curve : k_curve_names) {
        const std::string c = std::string("tonemap.curve=") + curve;
        EXPECT_EQ(flat(0.0f, 1.0f, {c}).image.pixels[0], 0.0f) << curve;
        const auto top = flat(0.5f, 131008.0f, {c}); // 65504
        EXPECT_EQ(top.image.pixels[0], 1.0f) << curve;
        const auto inf = flat(0.5f, 1e6f, {c});
        EXPECT_EQ(inf.image.pixels[0], 1.0f) << curve;
        const auto nan = render({"org.atoll.test.harness", "tonemap"},
                                {"org.atoll.test.harness.poison=true", "org.atoll.test.harness.gain=131008",
                                 "org.atoll.test.harness.value=0.5", c});
        // The NaN block is the bottom-left 4x4 (rows top to bottom here): black, its neighbours white.
        const uint32_t h = nan.image.height;
        EXPECT_EQ(nan.image.at(0, h - 1)[0], 0.0f) << curve;
        EXPECT_EQ(nan.image.at(3, h - 4)[1], 0.0f) << curve;
        EXPECT_EQ(nan.image.at(4, h - 1)[0], 1.0f) << curve << ": NaN reached a neighbour";
        for (float v : nan.image.pixels) ASSERT_TRUE(std::isfinite(v));
    }
}

TEST(TonemapGLTest, ReadsPostColorWhenAPostEffectWritesIt) {
    // org.atoll.test.chain_post writes (2, 0.25, 0) into post.color over the harness's grey.
    const auto f =
        render({"org.atoll.test.harness", "org.atoll.test.chain_post", "tonemap"}, {"tonemap.curve=reinhard"});
    EXPECT_EQ(f.output, "display.color");
    ASSERT_EQ(f.stats.passes.size(), 3u);
    EXPECT_NEAR(f.image.pixels[0], byte(atl::glsl::linear_to_srgb(2.0f / 3.0f)), 0.6f / 255.0f);
    EXPECT_NEAR(f.image.pixels[1], byte(atl::glsl::linear_to_srgb(0.2f)), 0.6f / 255.0f);
    EXPECT_EQ(f.image.pixels[2], 0.0f);
}

TEST(TonemapGLTest, DisabledItLeavesTheOutputAsBefore) {
    atl::host::Engine host(isolated_options({plugin_dir(), test_plugin_dir()}));
    host.load_plugins({"org.atoll.test.harness", "tonemap"});
    host.settings().width = host.settings().height = 16;
    host.set_enabled("org.atoll.tonemap", false);
    const auto stats = host.render_frame(0.0, 0);
    EXPECT_EQ(host.output_resource(), "scene.color");
    ASSERT_EQ(stats.passes.size(), 1u);
    EXPECT_EQ(stats.passes[0].name, "harness.fill");
    EXPECT_FALSE(host.read_resource("").display_encoded);
}

namespace {
// A lit HDR scene: a sun at 2.5 and a sky at 1.5 times its colours, so the curves have highlights
// to compress.
atl::image::Image lit(std::vector<std::string> assignments = {}) {
    const fs::path p = fs::temp_directory_path() / ("atoll-tonemap-" + std::to_string(::getpid()) + ".json");
    std::ofstream(p) << R"({"atoll_scene": 1, "output": {"width": 160, "height": 90},
      "camera": {"position": [0, 2.5, 6], "target": [0, 1, 0], "fov_y_degrees": 55},
      "plugins": {"sky": {"params": {"exposure": 1.5}},
        "lighting": {"entities": {"directional_light": [{"name": "sun", "intensity": 2.5}]}},
        "primitives": {"entities": {"box": [{"name": "box0", "position": [-1.5, 1, 0]}],
          "sphere": [{"name": "sphere0", "position": [1.5, 1, 0]}], "plane": [{"name": "ground"}]}},
        "tonemap": {"params": {"curve": "aces", "exposure_ev": 0}}}})";
    atl::host::Engine host(isolated_options({plugin_dir(), test_plugin_dir()}));
    host.apply_scene(atl::scene::load_scene_file(p.string()));
    for (const auto &a : assignments) host.apply_assignment(a);
    host.render_frame(0.0, 0);
    fs::remove(p);
    return host.read_resource("");
}
// Bit-exact on llvmpipe run to run (8-bit output); below the smallest mutation that must fail.
constexpr float k_golden_max = 3.0f;
constexpr double k_golden_mean = 0.1;
const fs::path k_golden = fs::path("plugins/tonemap/tests/golden/tonemap.png");
} // namespace

TEST(TonemapGLTest, MatchesGoldenImage) {
    const auto image = lit();
    ASSERT_TRUE(image.display_encoded);
    const auto r = compare_golden(image, source_dir() / k_golden, k_golden_max, k_golden_mean);
    std::printf("%s\n", r.message.c_str());
    EXPECT_TRUE(r.pass) << r.message;
}

TEST(TonemapGLTest, GoldenFailsWhenTheFeatureBreaks) {
    if (std::getenv("ATOLL_UPDATE_GOLDENS")) GTEST_SKIP();
    const std::vector<std::string> mutations = {
        "tonemap.curve=reinhard",
        "tonemap.curve=none",
        "tonemap.exposure_ev=0.25",
        "tonemap.exposure_ev=-0.25",
    };
    for (const auto &m : mutations) {
        const auto r = compare_golden(lit({m}), source_dir() / k_golden, k_golden_max, k_golden_mean, true);
        std::printf("mutation %s: %s\n", m.c_str(), r.message.c_str());
        EXPECT_FALSE(r.pass) << m << " still matches the golden: " << r.message;
    }
}

// The catalogue `atoll stress` runs (stress.json), over the harness's HDR grey at half max.
TEST(TonemapGLTest, StressCatalogue) {
    const auto r = run_atoll("stress " + (source_dir() / "plugins/tonemap/tests/stress_scene.json").string() +
                             " --case all --plugin-dir " + test_plugin_dir().string());
    std::printf("%s", r.output.c_str());
    // The harness's own catalogue holds cases that must fail (tests/plugins/harness_stress.json);
    // every tone-mapping case must pass.
    size_t passed = 0;
    std::istringstream lines(r.output);
    for (std::string line; std::getline(lines, line);) {
        if (line.rfind("PASS  tonemap.", 0) == 0) ++passed;
        EXPECT_NE(line.rfind("FAIL  tonemap.", 0), 0u) << line;
    }
    EXPECT_EQ(passed, 9u) << r.output;
}

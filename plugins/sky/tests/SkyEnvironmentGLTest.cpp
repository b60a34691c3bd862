// The sky's environment in a real GL context, read through the contract by the test plugin
// org.atoll.test.envprobe (tests/plugins/environment_probe.cpp) as a lit pass reads it: the
// white furnace, a uniform environment stays uniform at every level of the specular cube, the
// GPU's SH projection against the CPU's, the split-sum table against its C++ twin, prefiltering
// only when the environment changes, and no environment (and no environment code) without it.
#include "gl_test_support.hpp"

#include "atoll/glsl.hpp"
#include "image/image.hpp"
#include "scene/scene_file.hpp"

#define ATOLL_FN inline
namespace atl::glsl {
#include "atoll/environment.glsl"
#include "shaders/prefilter_math.glsl"
} // namespace atl::glsl
#undef ATOLL_FN

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>

using namespace atl::test;
namespace fs = std::filesystem;
namespace g = atl::glsl;

namespace {

const std::string k_white_sky =
    R"("sky": {"params": {"zenith_color": [1, 1, 1], "horizon_color": [1, 1, 1], "ground_color": [1, 1, 1]}})";
const std::string k_blue_sky =
    R"("sky": {"params": {"zenith_color": [0.1, 0.3, 0.8], "horizon_color": [0.9, 0.8, 0.6], "ground_color": [0.3, 0.2, 0.1], "sharpness": 2.0}})";

std::unique_ptr<atl::host::Engine> make_host(const std::string &sky, const std::string &probe, uint32_t w = 64,
                                             uint32_t h = 64) {
    const fs::path p = fs::temp_directory_path() / ("atoll-env-" + std::to_string(::getpid()) + ".json");
    std::ofstream(p) << R"({"atoll_scene": 1, "output": {"width": )" << w << R"(, "height": )" << h
                     << R"(, "resource": "scene.color"}, "plugins": {)" << sky
                     << R"(, "org.atoll.test.envprobe": {"params": {)" << probe << "}}}}";
    auto host = std::make_unique<atl::host::Engine>(isolated_options({plugin_dir(), test_plugin_dir()}));
    host->apply_scene(atl::scene::load_scene_file(p.string()));
    return host;
}

atl::image::Image render(atl::host::Engine &host, atl::host::FrameStats *stats = nullptr) {
    const auto s = host.render_frame(0.0, 0);
    if (stats) *stats = s;
    return host.read_resource("scene.color");
}

glm::vec3 pixel(const atl::image::Image &im, uint32_t x, uint32_t y) { // y from the top row
    const float *p = &im.pixels[(size_t(y) * im.width + x) * 4];
    return {p[0], p[1], p[2]};
}

int runs(const atl::host::FrameStats &s, const std::string &pass) {
    int n = 0;
    for (const auto &p : s.passes) n += p.name == pass && !p.skipped;
    return n;
}

} // namespace

// A white sphere under a uniform white sky (radiance 1) lit by the environment alone returns 1
// within 0.5% (the RGBA16F cube, table and target), and never more than 1 + 2^-10 (one step of
// RGBA16F at 1), at roughness 0..1, dielectric and metal.
TEST(SkyEnvironmentGLTest, WhiteFurnace) {
    for (float metallic : {0.0f, 1.0f})
        for (float roughness : {0.0f, 0.25f, 0.5f, 0.75f, 1.0f}) {
            auto host = make_host(k_white_sky, R"("mode": "sphere", "metallic": )" + std::to_string(metallic) +
                                                   R"(, "roughness": )" + std::to_string(roughness));
            const auto im = render(*host);
            float lo = 2, hi = 0;
            for (uint32_t y = 0; y < im.height; ++y)
                for (uint32_t x = 0; x < im.width; ++x) {
                    const float px = (x + 0.5f) / im.width * 2 - 1, py = (y + 0.5f) / im.height * 2 - 1;
                    if (px * px + py * py > 0.95f) continue; // the rim's pixels are half sky
                    const glm::vec3 c = pixel(im, x, y);
                    lo = std::min({lo, c.x, c.y, c.z});
                    hi = std::max({hi, c.x, c.y, c.z});
                }
            EXPECT_GE(lo, 0.995f) << "metallic " << metallic << " roughness " << roughness;
            EXPECT_LE(hi, 1.0f + 1.0f / 1024.0f) << "metallic " << metallic << " roughness " << roughness;
        }
}

// Every level of the specular cube of a uniform environment is that environment, and so is
// its irradiance: the prefilter's weights are normalised and the SH projection's solid angles
// sum to 4 pi.
TEST(SkyEnvironmentGLTest, UniformStaysUniform) {
    const std::string sky =
        R"("sky": {"params": {"zenith_color": [0.5, 1, 2], "horizon_color": [0.5, 1, 2], "ground_color": [0.5, 1, 2], "environment_size": 16}})";
    for (float roughness : {0.0f, 0.2f, 0.4f, 0.6f, 0.8f, 1.0f}) {
        auto host = make_host(sky, R"("mode": "radiance", "roughness": )" + std::to_string(roughness), 48, 24);
        const auto im = render(*host);
        for (uint32_t y = 0; y < im.height; ++y)
            for (uint32_t x = 0; x < im.width; ++x) {
                const glm::vec3 c = pixel(im, x, y);
                ASSERT_NEAR(c.x, 0.5f, 1e-3f) << roughness << " at " << x << "," << y;
                ASSERT_NEAR(c.y, 1.0f, 2e-3f) << roughness << " at " << x << "," << y;
                ASSERT_NEAR(c.z, 2.0f, 4e-3f) << roughness << " at " << x << "," << y;
            }
    }
    auto host = make_host(sky, R"("mode": "irradiance")", 48, 24);
    const auto im = render(*host);
    for (uint32_t y = 0; y < im.height; ++y)
        for (uint32_t x = 0; x < im.width; ++x) ASSERT_NEAR(pixel(im, x, y).z, 2.0f, 4e-3f) << x << "," << y;
}

// The GPU's SH projection of the sky's gradient (through the RGBA16F radiance cube) against the
// CPU's projection of the same gradient (atoll/common.glsl's sky_gradient, which the sky's
// gradient equals at the default ground_fade), compared as irradiance over directions.
TEST(SkyEnvironmentGLTest, ShMatchesTheCpu) {
    const int size = 32;
    auto host = make_host(k_blue_sky.substr(0, k_blue_sky.size() - 2) + R"(, "environment_size": 32}})",
                          R"("mode": "irradiance")", 48, 24);
    const auto im = render(*host);
    const glm::vec3 zenith(0.1f, 0.3f, 0.8f), horizon(0.9f, 0.8f, 0.6f), ground(0.3f, 0.2f, 0.1f);
    glm::vec4 sh[9] = {};
    for (int face = 0; face < 6; ++face)
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                const glm::vec3 d = g::cube_texel_direction(face, x, y, size);
                const glm::vec3 c =
                    g::sky_gradient(d, horizon, zenith, ground, 2.0f) * g::cube_texel_solid_angle(x, y, size);
                for (int i = 0; i < 9; ++i) sh[i] += glm::vec4(c * g::sh_basis(i, d), 0.0f);
            }
    float worst = 0;
    for (uint32_t y = 0; y < im.height; ++y)
        for (uint32_t x = 0; x < im.width; ++x) {
            const float lon = ((x + 0.5f) / im.width * 2 - 1) * 3.14159265f;
            const float lat = (0.5f - (y + 0.5f) / im.height) * 3.14159265f; // row 0 is the top
            const glm::vec3 d(std::cos(lat) * std::sin(lon), std::sin(lat), -std::cos(lat) * std::cos(lon));
            const glm::vec3 cpu = g::sh_irradiance_over_pi(sh, d);
            worst = std::max(worst, glm::length(pixel(im, x, y) - cpu) / glm::length(cpu));
        }
    EXPECT_LT(worst, 2e-3f); // RGBA16F's radiance and result: a few 2^-11 steps
    // Up is bluer than down: the projection is not just the average.
    EXPECT_GT(pixel(im, 24, 0).z / pixel(im, 24, 0).x, pixel(im, 24, 23).z / pixel(im, 24, 23).x);
}

// The split-sum table the GPU computed against split_sum_dfg on the CPU, texel for texel (a
// 64x64 probe draws one pixel per texel, at its centre).
TEST(SkyEnvironmentGLTest, BrdfTableMatchesTheCpu) {
    auto host = make_host(k_white_sky, R"("mode": "brdf")", 64, 64);
    const auto im = render(*host);
    float worst = 0;
    for (uint32_t y = 0; y < 64; y += 3)
        for (uint32_t x = 0; x < 64; x += 3) {
            const glm::vec2 cpu = g::split_sum_dfg(x / 63.0f, (63 - y) / 63.0f, 512u);
            const glm::vec3 gpu = pixel(im, x, y);
            worst = std::max({worst, std::abs(gpu.x - cpu.x), std::abs(gpu.y - cpu.y)});
        }
    EXPECT_LT(worst, 2e-3f);
    // Roughness 0 (bottom row) at n.v = 1 (right): A = 1, B = 0.
    EXPECT_NEAR(pixel(im, 63, 63).x, 1.0f, 1e-3f);
    EXPECT_NEAR(pixel(im, 63, 63).y, 0.0f, 1e-3f);
}

// The prefilter runs when the environment changes, not every frame; without the environment
// (the sky's `environment` off) the reader falls back and nothing is prefiltered.
TEST(SkyEnvironmentGLTest, PrefiltersOnlyOnChange) {
    auto host = make_host(k_blue_sky, R"("mode": "irradiance")", 16, 8);
    atl::host::FrameStats s;
    const auto first = render(*host, &s);
    EXPECT_EQ(runs(s, "sky.environment"), 1);
    EXPECT_EQ(runs(s, "sky.brdf"), 1);
    render(*host, &s);
    EXPECT_EQ(runs(s, "sky.environment"), 0);
    EXPECT_EQ(runs(s, "sky.brdf"), 0);
    host->apply_assignment("sky.haze_density=0.01"); // not part of the environment
    render(*host, &s);
    EXPECT_EQ(runs(s, "sky.environment"), 0);
    host->apply_assignment("sky.zenith_color=1,0,0");
    const auto red = render(*host, &s);
    EXPECT_EQ(runs(s, "sky.environment"), 1);
    EXPECT_EQ(runs(s, "sky.brdf"), 0);
    EXPECT_GT(pixel(red, 8, 0).x, pixel(first, 8, 0).x);
    host->apply_assignment("sky.environment=false");
    const auto off = render(*host, &s);
    EXPECT_EQ(runs(s, "sky.environment"), 0);
    for (uint32_t y = 0; y < off.height; ++y)
        for (uint32_t x = 0; x < off.width; ++x) EXPECT_EQ(pixel(off, x, y), glm::vec3(0.25f, 0.5f, 0.75f));
}

namespace {
// A test image beside the scene file make_host writes, named as a scene would name it.
std::string copy_beside_scene(const std::string &name) {
    const std::string copy = "atoll-env-" + std::to_string(::getpid()) + "-" + name;
    fs::copy_file(source_dir() / "tests/data/sky" / name, fs::temp_directory_path() / copy,
                  fs::copy_options::overwrite_existing);
    return "scene:" + copy;
}
} // namespace

// An equirectangular HDR file replaces the gradient in the sky and in the environment. Its
// image is (2, 1, 0.5) above the horizon and 0.25 below: a constant plus an odd function, whose
// SH irradiance is exact (the clamped cosine has no odd band above 1), so irradiance / pi is
// a + b n.y with a the mean and b half the difference of the two halves.
TEST(SkyEnvironmentGLTest, EnvironmentMapReplacesTheGradient) {
    const std::string map = copy_beside_scene("two_tone.hdr");
    const std::string sky = R"("sky": {"params": {"environment_map": ")" + map + R"(", "environment_size": 32}})";
    auto host = make_host(sky, R"("mode": "irradiance")", 48, 24);
    const auto im = render(*host);
    const glm::vec3 top(2.0f, 1.0f, 0.5f), bottom(0.25f);
    const glm::vec3 a = (top + bottom) * 0.5f, b = (top - bottom) * 0.5f;
    float worst = 0;
    for (uint32_t y = 0; y < im.height; ++y)
        for (uint32_t x = 0; x < im.width; ++x) {
            const float lat = (0.5f - (y + 0.5f) / im.height) * 3.14159265f;
            const glm::vec3 expected = a + b * std::sin(lat);
            worst = std::max(worst, glm::length(pixel(im, x, y) - expected) / glm::length(expected));
        }
    // The cube's texels that straddle the horizon blend the two halves: 1% here.
    EXPECT_LT(worst, 0.02f);
    // Straight up and straight down in the specular cube at roughness 0: the two colours.
    host->apply_assignment("org.atoll.test.envprobe.mode=radiance");
    host->apply_assignment("org.atoll.test.envprobe.roughness=0");
    const auto radiance = render(*host);
    EXPECT_LT(glm::length(pixel(radiance, 24, 0) - top), 0.01f);
    EXPECT_LT(glm::length(pixel(radiance, 24, 23) - bottom), 0.01f);
    // Without the file, the gradient (its default ground is brown-grey, not 0.25).
    auto plain = make_host(R"("sky": {})", R"("mode": "radiance", "roughness": 0)", 48, 24);
    EXPECT_GT(glm::length(pixel(render(*plain), 24, 23) - bottom), 0.05f);
}

// A bad file fails the frame with a message naming the parameter, the file and the fix.
TEST(SkyEnvironmentGLTest, BadEnvironmentMapIsAClearError) {
    const std::vector<std::pair<std::string, std::string>> cases = {
        {copy_beside_scene("square.hdr"), "twice as wide as high"},
        {copy_beside_scene("not_an_image.hdr"), "not_an_image.hdr"},
        {"scene:no-such-sky.hdr", "no-such-sky.hdr"},
    };
    for (const auto &[map, expected] : cases) {
        auto host =
            make_host(R"("sky": {"params": {"environment_map": ")" + map + R"("}})", R"("mode": "irradiance")", 16, 8);
        try {
            host->render_frame(0.0, 0);
            ADD_FAILURE() << map << " rendered";
        } catch (const std::exception &e) {
            const std::string what = e.what();
            EXPECT_NE(what.find("sky.environment_map '" + map + "'"), std::string::npos) << what;
            EXPECT_NE(what.find(expected), std::string::npos) << what;
        }
    }
}

// A cube map resource must be square, given and without layers: the host refuses another at
// registration, and the plugin does not load.
TEST(SkyEnvironmentGLTest, AMisshapenCubeIsRefused) {
    atl::host::Engine host(isolated_options({test_plugin_dir()}));
    try {
        host.load_plugins({"org.atoll.test.badcube"});
        ADD_FAILURE() << "a 16x8 cube map was accepted";
    } catch (const std::exception &e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("envprobe.cube"), std::string::npos) << what;
        EXPECT_NE(what.find("width == height"), std::string::npos) << what;
    }
    EXPECT_FALSE(host.is_loaded("org.atoll.test.badcube"));
}

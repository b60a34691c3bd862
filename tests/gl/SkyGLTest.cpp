// The sky plugin alone in a test host: its image against a golden file (Magnum-style max and
// mean thresholds) and against the CPU evaluation of the same shared GLSL function.
#include "gl_test_support.hpp"

#include "atoll/glsl.hpp"
#include "host/camera.hpp"
#include "image/image.hpp"
#include "scene/scene_file.hpp"

#include <glm/gtc/type_ptr.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace atl::test;

namespace {

atl::image::Image render_sky(atl::host::Engine &host, const std::vector<std::string> &assignments = {}) {
    host.apply_scene(atl::scene::load_scene_file((source_dir() / "scenes/sky.json").string()));
    for (const auto &a : assignments) host.apply_assignment(a);
    host.settings().width = 160;
    host.settings().height = 90;
    host.render_frame(0.0, 0);
    return host.read_resource("scene.color");
}

const auto k_golden = source_dir() / "tests/golden/sky.png";
// One 8-bit step at most (rounding differs between llvmpipe versions), and tiny on average.
// Alpha counts: the sky clears the whole target, alpha included.
constexpr float k_golden_max = 1.5f;
constexpr double k_golden_mean = 0.1;

} // namespace

TEST(SkyGLTest, MatchesGoldenImage) {
    atl::host::Engine host(isolated_options({plugin_dir()}));
    const auto r = compare_golden(render_sky(host), k_golden, k_golden_max, k_golden_mean, false, Channels::rgba);
    EXPECT_TRUE(r.pass) << r.message;
}

// Each of the gradient's inputs, changed a little, fails the golden.
TEST(SkyGLTest, GoldenFailsWhenTheGradientChanges) {
    const std::vector<std::string> mutations = {
        "sky.sharpness=1.3",               // a softer horizon
        "sky.zenith_color=0.10,0.30,0.70", // a zenith 0.08 darker in blue
        "sky.horizon_color=0.75,0.80,0.95",
        "sky.ground_color=0.25,0.22,0.30", // below the horizon, the bottom rows only
        "sky.exposure=0.97",
        "sky.resolution_scale=0.5", // the quality knob: shaded at half size, upsampled
    };
    for (const auto &m : mutations) {
        atl::host::Engine host(isolated_options({plugin_dir()}));
        const auto r =
            compare_golden(render_sky(host, {m}), k_golden, k_golden_max, k_golden_mean, true, Channels::rgba);
        std::printf("mutation %s: %s\n", m.c_str(), r.message.c_str());
        EXPECT_FALSE(r.pass) << m << " still matches the golden: " << r.message;
    }
}

TEST(SkyGLTest, AgreesWithCpuEvaluationOfSharedMath) {
    atl::host::Engine host(isolated_options({plugin_dir()}));
    const auto image = render_sky(host);
    const auto scene = atl::scene::load_scene_file((source_dir() / "scenes/sky.json").string());
    const atoll_camera cam = atl::host::make_camera(scene.camera, image.width, image.height);
    const glm::mat4 inverse = glm::inverse(glm::make_mat4(cam.projection) * glm::make_mat4(cam.view));
    const glm::vec3 eye = glm::make_vec3(cam.position);
    auto color = [&](const char *name) {
        auto v = host.parameter("sky", name);
        return glm::vec3(v.v[0], v.v[1], v.v[2]);
    };
    const float sharpness = static_cast<float>(host.parameter("sky", "sharpness").f);
    float worst = 0;
    for (uint32_t y = 0; y < image.height; y += 7) {
        for (uint32_t x = 0; x < image.width; x += 11) {
            // Row 0 of the image is the top; GL's fragment y counts from the bottom.
            const glm::vec2 frag(x + 0.5f, image.height - 1 - y + 0.5f);
            const glm::vec2 ndc = frag / glm::vec2(image.width, image.height) * 2.0f - 1.0f;
            const glm::vec4 far_point = inverse * glm::vec4(ndc, 1.0f, 1.0f);
            const glm::vec3 dir = glm::vec3(far_point) / far_point.w - eye;
            const glm::vec3 expected = atl::glsl::sky_gradient(dir, color("horizon_color"), color("zenith_color"),
                                                               color("ground_color"), sharpness);
            for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(image.at(x, y)[c] - expected[c]));
        }
    }
    // RGBA16F storage keeps 11 significant bits: about 5e-4 relative.
    EXPECT_LT(worst, 2e-3f);
}

TEST(SkyGLTest, ParameterChangesTheImage) {
    atl::host::Engine host(isolated_options({plugin_dir()}));
    const auto before = render_sky(host);
    host.apply_assignment("sky.exposure=0");
    host.render_frame(0.0, 1);
    const auto after = host.read_resource("scene.color");
    for (size_t k = 0; k < after.pixels.size(); k += 4) ASSERT_EQ(after.pixels[k], 0.0f);
    EXPECT_GT(before.pixels[0], 0.0f);
}

// The sky plugin alone in a test host: its image against a golden file (Magnum-style max and
// mean thresholds) and against the CPU evaluation of the same shared GLSL function.
#include "gl_test_support.hpp"

#include "atoll/glsl.hpp"
#include "host/camera.hpp"
#include "image/image.hpp"
#include "scene/scene_file.hpp"

#include <glm/gtc/type_ptr.hpp>

#include <cmath>
#include <cstdlib>

using namespace atl::test;

namespace {

atl::image::Image render_sky(atl::host::Host &host) {
    host.apply_scene(atl::scene::load_scene_file((source_dir() / "scenes/sky.json").string()));
    host.settings().width = 160;
    host.settings().height = 90;
    host.render_frame(0.0, 0);
    return host.read_resource("scene.color");
}

} // namespace

TEST(SkyGLTest, MatchesGoldenImage) {
    atl::host::Host host(isolated_options({plugin_dir()}));
    const auto linear = render_sky(host);
    auto srgb = atl::image::encode_srgb(linear);
    for (float &v : srgb.pixels) v = std::round(v * 255.0f) / 255.0f; // what the 8-bit PNG stores
    const auto golden_path = (source_dir() / "tests/golden/sky.png").string();
    if (std::getenv("ATOLL_UPDATE_GOLDENS")) {
        atl::image::write_image(golden_path, linear);
        GTEST_SKIP() << "golden image written to " << golden_path;
    }
    const auto golden = atl::image::read_image(golden_path);
    const auto diff = atl::image::compare(srgb, golden);
    // One 8-bit step at most (rounding differs between llvmpipe versions), and tiny on average.
    EXPECT_LE(diff.max, 1.5f / 255.0f) << "max delta " << diff.max * 255.0f << " (8-bit steps)";
    EXPECT_LE(diff.mean, 0.1 / 255.0) << "mean delta " << diff.mean * 255.0 << " (8-bit steps)";
}

TEST(SkyGLTest, AgreesWithCpuEvaluationOfSharedMath) {
    atl::host::Host host(isolated_options({plugin_dir()}));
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
    atl::host::Host host(isolated_options({plugin_dir()}));
    const auto before = render_sky(host);
    host.apply_assignment("sky.exposure=0");
    host.render_frame(0.0, 1);
    const auto after = host.read_resource("scene.color");
    for (size_t k = 0; k < after.pixels.size(); k += 4) ASSERT_EQ(after.pixels[k], 0.0f);
    EXPECT_GT(before.pixels[0], 0.0f);
}

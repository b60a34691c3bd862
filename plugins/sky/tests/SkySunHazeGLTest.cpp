// The sky's sun and haze in a real GL context: the sun disc sits where the brightest directional
// light of the lighting plugin's list comes from (and moves with it), nothing changes without
// one, degenerate light directions stay finite; the haze pass exists only with a density, leaves
// the sky alone and blends the surface towards the sky by the CPU evaluation of haze.glsl.
#include "gl_test_support.hpp"

#include "atoll/glsl.hpp"
#include "host/camera.hpp"
#include "image/image.hpp"
#include "metrics/stress_run.hpp"
#include "scene/scene_file.hpp"

#define ATOLL_FN inline
namespace atl::glsl {
#include "shaders/haze.glsl"
} // namespace atl::glsl
#undef ATOLL_FN

#include <glm/gtc/type_ptr.hpp>

#include <cmath>
#include <fstream>
#include <iterator>
#include <memory>

using namespace atl::test;
namespace fs = std::filesystem;

namespace {

constexpr uint32_t k_w = 160, k_h = 90;
const std::string k_sky =
    R"("sky": {"params": {"zenith_color": [0.1, 0.3, 0.78], "horizon_color": [0.75, 0.85, 0.95], "sharpness": 1.5}})";
// Looking north (-z) and a little up: a sun in front of the camera is on screen.
const std::string k_camera =
    R"({"position": [0, 2, 0], "target": [0, 2.4, -1], "fov_y_degrees": 60, "near": 0.5, "far": 500})";

std::string lights(const std::string &directional) {
    return R"(, "lighting": {"entities": {"directional_light": [)" + directional + "]}}";
}

std::unique_ptr<atl::host::Engine> make_host(const std::string &plugins, const std::string &camera = k_camera) {
    const fs::path p = fs::temp_directory_path() / ("atoll-sky-" + std::to_string(::getpid()) + ".json");
    std::ofstream(p)
        << R"({"atoll_scene": 1, "output": {"width": 160, "height": 90, "resource": "scene.color"}, "camera": )"
        << camera << R"(, "plugins": {)" << plugins << "}}";
    auto host = std::make_unique<atl::host::Engine>(isolated_options({plugin_dir()}));
    host->apply_scene(atl::scene::load_scene_file(p.string()));
    return host;
}

atl::image::Image render(atl::host::Engine &host, atl::host::FrameStats *stats = nullptr) {
    const auto s = host.render_frame(0.0, 0);
    if (stats) *stats = s;
    return host.read_resource("scene.color");
}

atl::image::Image render(const std::string &plugins, const std::vector<std::string> &assignments = {}) {
    auto host = make_host(plugins);
    for (const auto &a : assignments) host->apply_assignment(a);
    return render(*host);
}

atoll_camera camera_of(atl::host::Engine &host) { return atl::host::make_camera(host.settings().camera, k_w, k_h); }

// Where a direction at infinity lands, in pixels from the top-left corner.
glm::vec2 project_direction(const atoll_camera &cam, glm::vec3 direction) {
    const glm::vec4 clip = glm::make_mat4(cam.projection) * glm::make_mat4(cam.view) * glm::vec4(direction, 0.0f);
    const glm::vec2 ndc = glm::vec2(clip) / clip.w;
    return {(ndc.x + 1.0f) * 0.5f * k_w, (1.0f - ndc.y) * 0.5f * k_h};
}

struct Disc {
    size_t pixels = 0;
    glm::vec2 centre{0};
    glm::vec3 color{0}; // brightest pixel
};

// Pixels brighter than any sky colour of these tests (R + G + B at most 2.6, 3.7 with the glow):
// the disc (about 20 times the light, 54 for a white one).
Disc find_disc(const atl::image::Image &im, float above = 10.0f) {
    Disc d;
    float brightest = 0;
    for (uint32_t y = 0; y < im.height; ++y)
        for (uint32_t x = 0; x < im.width; ++x) {
            const float *p = im.at(x, y);
            const float sum = p[0] + p[1] + p[2];
            if (sum <= above) continue;
            ++d.pixels;
            d.centre += glm::vec2(x + 0.5f, y + 0.5f);
            if (sum > brightest) brightest = sum, d.color = {p[0], p[1], p[2]};
        }
    if (d.pixels) d.centre /= float(d.pixels);
    return d;
}

float max_difference(const atl::image::Image &a, const atl::image::Image &b) {
    float m = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i)
        if (i % 4 != 3) m = std::max(m, std::abs(a.pixels[i] - b.pixels[i]));
    return m;
}

size_t non_finite(const atl::image::Image &im) {
    size_t n = 0;
    for (float v : im.pixels) n += !std::isfinite(v);
    return n;
}

} // namespace

TEST(SkySunHazeGLTest, SunDiscSitsWhereTheLightComesFromAndMovesWithIt) {
    auto host = make_host(k_sky + lights(R"({"name": "sun", "direction": [0.2, -0.3, 1], "shadows": false})"));
    const auto first = find_disc(render(*host));
    const glm::vec2 expected = project_direction(camera_of(*host), -glm::normalize(glm::vec3(0.2f, -0.3f, 1.0f)));
    ASSERT_GT(first.pixels, 4u) << "no sun disc";
    EXPECT_LT(glm::distance(first.centre, expected), 0.75f)
        << "disc at " << first.centre.x << "," << first.centre.y << ", light from " << expected.x << "," << expected.y;

    host->apply_assignment("lighting.directional_light[sun].direction=-0.4,-0.15,1");
    const auto moved = find_disc(render(*host));
    const glm::vec2 expected_moved =
        project_direction(camera_of(*host), -glm::normalize(glm::vec3(-0.4f, -0.15f, 1.0f)));
    ASSERT_GT(moved.pixels, 4u);
    EXPECT_LT(glm::distance(moved.centre, expected_moved), 0.75f);
    EXPECT_GT(glm::distance(moved.centre, first.centre), 20.0f); // it followed the light

    // No disc without a disc size; the glow alone stays below the threshold.
    host->apply_assignment("sky.sun_size_degrees=0");
    EXPECT_EQ(find_disc(render(*host)).pixels, 0u);
}

TEST(SkySunHazeGLTest, TheBrightestDirectionalLightIsTheSunTintedByItsColour) {
    // The dim fill casts shadows, so it comes first in lights.data: "first" would pick it.
    const auto image = render(k_sky + lights(R"({"name": "fill", "direction": [-0.4, -0.15, 1], "intensity": 0.3},
        {"name": "sun", "direction": [0.2, -0.3, 1], "color": [1.0, 0.5, 0.25], "intensity": 2, "shadows": false})"));
    auto host = make_host(k_sky);
    const auto disc = find_disc(image);
    ASSERT_GT(disc.pixels, 4u);
    EXPECT_LT(
        glm::distance(disc.centre, project_direction(camera_of(*host), -glm::normalize(glm::vec3(0.2f, -0.3f, 1.0f)))),
        0.75f);
    // Inside the disc its radiance dwarfs the sky's: the colour's ratios are the light's.
    EXPECT_NEAR(disc.color.g / disc.color.r, 0.5f, 0.05f);
    EXPECT_NEAR(disc.color.b / disc.color.r, 0.25f, 0.05f);
    EXPECT_NEAR(disc.color.r, 20.0f * 2.0f, 2.0f); // sun_disc (20) * colour * intensity, plus sky and glow
}

TEST(SkySunHazeGLTest, WithoutADirectionalLightTheSkyIsTheGradient) {
    const auto plain = render(k_sky);
    // Only a point light, or the sun switched off: the list has no directional light.
    const auto point =
        render(k_sky + R"(, "lighting": {"entities": {"point_light": [{"name": "p", "position": [0, 5, -5]}]}})");
    EXPECT_EQ(max_difference(plain, point), 0.0f);
    const auto off = render(k_sky + lights(R"({"name": "sun", "direction": [0.2, -0.3, 1], "enabled": false})"));
    EXPECT_EQ(max_difference(plain, off), 0.0f);
    const auto dark = render(k_sky + lights(R"({"name": "sun", "direction": [0.2, -0.3, 1], "intensity": 0})"));
    EXPECT_EQ(max_difference(plain, dark), 0.0f);
}

TEST(SkySunHazeGLTest, DegenerateLightDirectionsStayFiniteAndTheSunSets) {
    const std::string sun =
        R"({"name": "sun", "direction": [0.2, -0.3, 1], "intensity": 64, "color": [64, 64, 64], "shadows": false})";
    auto host = make_host(k_sky + lights(sun));
    const std::array<float, 3> looks[] = {{0, 2.4f, -1}, {0, 3, 0}, {0, 1, 0}}; // forward, straight up, straight down
    for (const char *direction : {"0,-1,0", "0,1,0", "0,0,0", "0,0,1", "1e-30,0,0"}) {
        for (const auto &look : looks) {
            host->apply_assignment(std::string("lighting.directional_light[sun].direction=") + direction);
            host->settings().camera.target = look;
            const auto im = render(*host);
            EXPECT_EQ(non_finite(im), 0u) << "direction " << direction << ", looking at y " << look[1];
            float m = 0;
            for (float v : im.pixels) m = std::max(m, v);
            EXPECT_LE(m, 65.0f) << direction; // sky <= 1 plus the sun's term, capped at 64 per channel
        }
    }
    // Light pointing up: the sun is below the horizon, and no disc shows looking at the horizon.
    host->apply_assignment("lighting.directional_light[sun].direction=0.2,0.3,-1");
    host->apply_assignment("lighting.directional_light[sun].intensity=1");
    host->apply_assignment("lighting.directional_light[sun].color=1,1,1");
    host->settings().camera.target = {0, 1.9f, -1};
    EXPECT_EQ(find_disc(render(*host)).pixels, 0u);
}

TEST(SkySunHazeGLTest, StressCataloguePassesWithALightList) {
    auto host =
        make_host(k_sky + lights(R"({"name": "sun", "direction": [0.2, -0.3, 1]})") +
                  R"(, "primitives": {"entities": {"plane": [{"name": "sea", "position": [0, 0, 0], "size": 900}]}})");
    const auto path = source_dir() / "plugins/sky/stress.json";
    std::ifstream in(path);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto cases = atl::metrics::parse_stress_file(text, path.string(), "org.atoll.sky", host->settings().camera);
    ASSERT_GE(cases.size(), 25u);
    const atl::metrics::HostSnapshot start(*host);
    for (const auto &c : cases) {
        start.restore(*host);
        const auto r = atl::metrics::run_stress_case(*host, c, 0.0);
        EXPECT_TRUE(r.pass) << c.name << ": " << r.detail;
    }
}

namespace {
// A grey plane at height 0 under a camera 4 units up, looking at the horizon: every pixel below
// it is the plane, at a distance known from the ray.
const std::string k_ground =
    k_sky +
    R"(, "primitives": {"entities": {"plane": [{"name": "ground", "position": [0, 0, 0], "size": 4000, "color": [0.2, 0.2, 0.2]}]}})";
const std::string k_low_camera =
    R"({"position": [0, 4, 0], "target": [0, 3.8, -1], "fov_y_degrees": 60, "near": 0.5, "far": 2000})";

bool has_pass(const atl::host::FrameStats &s, const std::string &name) {
    for (const auto &p : s.passes)
        if (p.name == name) return true;
    return false;
}
} // namespace

TEST(SkySunHazeGLTest, HazePassExistsOnlyWithADensity) {
    auto host = make_host(k_ground, k_low_camera);
    atl::host::FrameStats stats;
    render(*host, &stats);
    EXPECT_FALSE(has_pass(stats, "sky.haze"));
    for (const auto &c : stats.culled) EXPECT_NE(c, "sky.haze"); // not even culled: left out
    host->apply_assignment("sky.haze_density=0.01");
    render(*host, &stats);
    ASSERT_TRUE(has_pass(stats, "sky.haze"));
    // After the opaque geometry that writes the depth it reads.
    size_t haze = 0, draw = 0;
    for (size_t i = 0; i < stats.passes.size(); ++i) {
        if (stats.passes[i].name == "sky.haze") haze = i;
        if (stats.passes[i].name.starts_with("primitives.")) draw = i;
    }
    EXPECT_GT(haze, draw);
}

TEST(SkySunHazeGLTest, HazeBlendsTheSurfaceTowardsTheSkyByDistanceAndLeavesTheSky) {
    for (const char *falloff : {"0", "0.2"}) {
        auto host = make_host(k_ground, k_low_camera);
        const auto clear = render(*host);
        host->apply_assignment("sky.haze_density=0.01");
        host->apply_assignment(std::string("sky.haze_height_falloff=") + falloff);
        const auto hazy = render(*host);
        const atoll_camera cam = camera_of(*host);
        const glm::mat4 inverse = glm::inverse(glm::make_mat4(cam.projection) * glm::make_mat4(cam.view));
        const glm::vec3 eye = glm::make_vec3(cam.position);
        const glm::vec3 horizon(0.75f, 0.85f, 0.95f), zenith(0.1f, 0.3f, 0.78f), ground(0.25f, 0.22f, 0.20f);
        float worst = 0, sky_worst = 0, most = 0;
        for (uint32_t y = 0; y < k_h; y += 3) {
            for (uint32_t x = 0; x < k_w; x += 7) {
                const glm::vec2 ndc = glm::vec2(x + 0.5f, k_h - 1 - y + 0.5f) / glm::vec2(k_w, k_h) * 2.0f - 1.0f;
                const glm::vec4 far_point = inverse * glm::vec4(ndc, 1.0f, 1.0f);
                const glm::vec3 dir = glm::normalize(glm::vec3(far_point) / far_point.w - eye);
                const float *a = clear.at(x, y), *b = hazy.at(x, y);
                if (dir.y > -0.01f) { // sky, or the plane too near the horizon to place exactly
                    if (dir.y > 0.01f)
                        for (int c = 0; c < 3; ++c) sky_worst = std::max(sky_worst, std::abs(a[c] - b[c]));
                    continue;
                }
                const float dist = -eye.y / dir.y;
                if (dist > 1500.0f) continue; // beyond the far plane
                const float f = atl::glsl::haze_amount(0.01f, std::stof(falloff), eye.y, dir.y, dist);
                const glm::vec3 sky =
                    atl::glsl::sky_gradient(glm::vec3(dir.x, 0.0f, dir.z), horizon, zenith, ground, 1.5f);
                most = std::max(most, f);
                for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(b[c] - (a[c] * (1 - f) + sky[c] * f)));
            }
        }
        EXPECT_EQ(sky_worst, 0.0f) << "the haze changed the sky (falloff " << falloff << ")";
        EXPECT_GT(most, 0.5f); // the far plane is mostly haze
        EXPECT_LT(worst, 4e-3f) << "falloff " << falloff;
    }
}

TEST(SkySunHazeGLTest, HazeLeavesTheSkyAndItsSunAlone) {
    // Depth 1 everywhere: the haze pass runs but must change no pixel, the disc included (the
    // haze's colour has the glow, not the disc, so hazing a sky pixel would show there).
    auto host = make_host(k_sky + lights(R"({"name": "sun", "direction": [0.2, -0.3, 1], "shadows": false})"));
    const auto clear = render(*host);
    host->apply_assignment("sky.haze_density=10");
    atl::host::FrameStats stats;
    const auto hazy = render(*host, &stats);
    ASSERT_TRUE(has_pass(stats, "sky.haze"));
    ASSERT_GT(find_disc(clear).pixels, 4u);
    EXPECT_EQ(max_difference(clear, hazy), 0.0f);
}

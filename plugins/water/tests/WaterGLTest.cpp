// The water plugin in a real GL context: over the test clear plugin alone, then around the
// island terrain lit by the lighting plugin. It draws and animates, repeats after its period at
// late times, refuses steepness above the self-intersection limit, survives 0 and 10^4 waves,
// dt = 0 and negative dt and a camera under water without a NaN, and matches goldens at two
// times that fail when a feature breaks.
#include "gl_test_support.hpp"

#include "image/image.hpp"
#include "metrics/stress_run.hpp"
#include "scene/scene_file.hpp"
#include "util/log.hpp"

#include <glad/gl.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <memory>

using namespace atl::test;
namespace fs = std::filesystem;

namespace {

// Over the clear plugin (far-plane depth: deep water everywhere), default sun, 160x90.
const std::string k_alone = R"("org.atoll.test.clear": {}, "water": {"params": {"level": 0.5}})";

// scenes/water.json at 160x90 with a coarser terrain: shore fade, shadows, both lights.
const std::string k_dry_island = R"(
  "org.atoll.test.clear": {},
  "terrain": {"params": {"heightmap": "island", "mesh_resolution": 129, "world_size": 64, "height_scale": 8}},
  "lighting": {"params": {"ambient_color": [0.16, 0.19, 0.24], "shadow_map_size": "1024", "pcf_radius": 1,
                          "shadow_center": [0, 2, 8], "shadow_radius": 40},
    "entities": {"directional_light": [{"name": "sun", "direction": [0.5, -0.55, 0.65], "color": [1.0, 0.93, 0.8]}],
                 "point_light": [{"name": "lagoon", "position": [6, 1.5, 16], "color": [1.0, 0.6, 0.3], "intensity": 3.0}]}},
  "primitives": {"entities": {"box": [{"name": "post", "position": [-6, 1.5, 20], "size": [1.5, 5, 1.5]}]}})";
const std::string k_island =
    k_dry_island + R"(, "water": {"params": {"level": 0.6, "wavelength": 6, "amplitude": 0.12, "steepness": 0.6}})";

const std::string k_camera =
    R"({"position": [0, 14, 44], "target": [0, 1, 0], "fov_y_degrees": 55, "near": 0.5, "far": 500})";

std::unique_ptr<atl::host::Engine> make_host(const std::string &plugins, const std::string &camera = k_camera) {
    const fs::path p = fs::temp_directory_path() / ("atoll-water-" + std::to_string(::getpid()) + ".json");
    std::ofstream(p) << R"({"atoll_scene": 1, "output": {"width": 160, "height": 90}, "camera": )" << camera
                     << R"(, "plugins": {)" << plugins << "}}";
    auto host = std::make_unique<atl::host::Engine>(isolated_options({plugin_dir(), test_plugin_dir()}));
    host->apply_scene(atl::scene::load_scene_file(p.string()));
    return host;
}

void apply_edits(atl::host::Engine &host, const std::vector<std::string> &assignments) {
    // "+plugin.kind[name]" adds an entity, "-plugin.kind[name]" removes one, as --add and --remove.
    for (const auto &a : assignments) {
        if (a[0] == '+' || a[0] == '-') host.apply_entity_command(a.substr(1), a[0] == '+');
        else host.apply_assignment(a);
    }
}

atl::image::Image render(const std::string &plugins, std::vector<std::string> assignments = {}, double time = 0.0,
                         const std::string &camera = k_camera) {
    auto host = make_host(plugins, camera);
    apply_edits(*host, assignments);
    host->render_frame(time, 0);
    return host->read_resource("scene.color");
}

float max_difference(const atl::image::Image &a, const atl::image::Image &b) {
    float m = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i)
        if (i % 4 != 3) m = std::max(m, std::abs(a.pixels[i] - b.pixels[i]));
    return m;
}
size_t differing(const atl::image::Image &a, const atl::image::Image &b, float by = 0.02f) {
    size_t n = 0;
    for (size_t i = 0; i < a.pixels.size(); i += 4)
        n += std::abs(a.pixels[i] - b.pixels[i]) + std::abs(a.pixels[i + 1] - b.pixels[i + 1]) +
                 std::abs(a.pixels[i + 2] - b.pixels[i + 2]) >
             by;
    return n;
}
void expect_finite(const atl::image::Image &im, const std::string &what) {
    size_t bad = 0;
    for (float v : im.pixels) bad += !std::isfinite(v);
    EXPECT_EQ(bad, 0u) << what << ": non-finite values";
}

} // namespace

TEST(WaterGLTest, DrawsAndAnimatesBothModels) {
    const auto none = render(R"("org.atoll.test.clear": {})");
    for (const char *model : {"gerstner", "blend"}) {
        const std::string m = std::string("water.model=") + model;
        const auto a = render(k_alone, {m}, 0.0), b = render(k_alone, {m}, 1.0);
        expect_finite(a, model);
        EXPECT_GT(differing(none, a), 160u * 90u / 3) << model << ": the water should cover the lower view";
        EXPECT_GT(differing(a, b, 0.005f), 200u) << model << ": the surface should move between t = 0 and 1";
    }
}

// Each wave's phase is wrapped in double on the CPU, so after 1e6 and 1e9 seconds the surface at
// t and at t plus the repeat period is the one at t, to float rounding of the phase.
TEST(WaterGLTest, RepeatsAfterItsPeriodAtLateTimes) {
    for (const char *model : {"gerstner", "blend"}) {
        const std::string m = std::string("water.model=") + model;
        const double period = std::string(model) == "gerstner" ? 120.0 : 4.0; // repeat_period, blend_period
        for (double t : {0.0, 1e6, 1e9}) {
            const auto a = render(k_island, {m}, t + 0.5), b = render(k_island, {m}, t + 0.5 + period);
            expect_finite(a, model);
            EXPECT_LT(max_difference(a, b), 0.01f) << model << " at t = " << t;
        }
        // And the late image is the early one: nothing drifts with the magnitude of t.
        const auto early = render(k_island, {m}, 0.5),
                   late = render(k_island, {m}, 0.5 + std::round(1e9 / period) * period);
        EXPECT_LT(max_difference(early, late), 0.02f) << model;
    }
}

TEST(WaterGLTest, SteepnessAboveTheLimitIsRefusedNamingIt) {
    auto host = make_host(k_alone);
    for (const char *s : {"0", "0.5", "1"}) {
        host->apply_assignment(std::string("water.steepness=") + s);
        EXPECT_NO_THROW(host->render_frame(0.0, 0)) << s;
        expect_finite(host->read_resource("scene.color"), std::string("steepness ") + s);
    }
    host->apply_assignment("water.steepness=1.25");
    try {
        host->render_frame(0.0, 0);
        ADD_FAILURE() << "steepness 1.25 was accepted";
    } catch (const std::exception &e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("water.steepness is 1.25, above the self-intersection limit 1"), std::string::npos) << what;
        EXPECT_NE(what.find("set water.steepness to at most 1"), std::string::npos) << what;
    }
    host->apply_assignment("water.steepness=0.5");
    EXPECT_NO_THROW(host->render_frame(0.0, 0)) << "a refused frame leaves the plugin usable";
    EXPECT_THROW(host->apply_assignment("water.wavelength=0"), std::runtime_error);
    host->apply_assignment("water.resolution=100");
    LogCapture log;
    EXPECT_THROW(host->render_frame(0.0, 0), std::runtime_error);
    EXPECT_TRUE(log.contains("water.resolution is 100, not a multiple of 16")) << log.all();
}

TEST(WaterGLTest, NoWavesAndTenThousandWaves) {
    const auto flat = render(k_alone, {"water.wave_count=0"});
    expect_finite(flat, "0 waves");
    EXPECT_EQ(max_difference(flat, render(k_alone, {"water.wave_count=0"}, 7.0)), 0.0f) << "no wave, no motion";
    // lod_distance 0: at one cell per tile every wave is shorter than four cells and would fade.
    const auto many = render(k_alone, {"water.wave_count=10000", "water.resolution=16", "water.lod_distance=0"}, 3.0);
    expect_finite(many, "10^4 waves");
    EXPECT_GT(differing(flat, many), 100u);
}

// The surface is a function of the time alone: the same time twice (dt = 0) gives the same
// image, and going back (dt < 0) gives the image of the earlier time.
TEST(WaterGLTest, ZeroAndNegativeTimeSteps) {
    auto host = make_host(k_alone);
    host->render_frame(2.0, 0);
    const auto a = host->read_resource("scene.color");
    host->render_frame(2.0, 1);
    EXPECT_EQ(max_difference(a, host->read_resource("scene.color")), 0.0f);
    host->render_frame(1.0, 2);
    const auto back = host->read_resource("scene.color");
    EXPECT_EQ(max_difference(back, render(k_alone, {}, 1.0)), 0.0f);
    EXPECT_GT(differing(a, back, 0.005f), 100u);
}

TEST(WaterGLTest, CameraUnderTheSurface) {
    const std::string below = R"({"position": [10, -0.5, 30], "target": [0, 0.5, 0], "near": 0.1, "far": 500})";
    for (const char *model : {"gerstner", "blend"}) {
        const auto im = render(k_island, {std::string("water.model=") + model}, 1.0, below);
        expect_finite(im, model);
        const auto dry = render(k_dry_island, {}, 1.0, below);
        EXPECT_GT(differing(dry, im), 500u) << model << ": the surface should be seen from below";
    }
}

TEST(WaterGLTest, CullingChangesNothingVisible) {
    const std::string side = R"({"position": [70, 6, 70], "target": [90, 0, 40], "near": 0.5, "far": 500})";
    const auto culled = render(k_island, {}, 1.0, side), all = render(k_island, {"water.cull=false"}, 1.0, side);
    EXPECT_EQ(max_difference(culled, all), 0.0f);
}

namespace {
// The tiles and triangles the last frame drew, from the plugin's debug line.
std::pair<int, long> drawn(const LogCapture &log) {
    int tiles = -1;
    long triangles = -1;
    for (const auto &l : log.lines())
        if (const auto at = l.find("water.draw: "); at != std::string::npos)
            std::sscanf(l.c_str() + at, "water.draw: %d of 256 tiles, %ld triangles", &tiles, &triangles);
    return {tiles, triangles};
}
} // namespace

// What is not seen is not drawn: tiles outside the view are skipped, and far tiles are coarser.
TEST(WaterGLTest, CostFollowsWhatIsSeen) {
    std::pair<int, long> full, lod, side;
    {
        LogCapture log;
        render(k_island, {"water.lod_distance=0"});
        full = drawn(log);
    }
    {
        LogCapture log;
        render(k_island, {"water.lod_distance=24"});
        lod = drawn(log);
    }
    {
        LogCapture log;
        render(k_island, {"water.lod_distance=0"}, 0.0, R"({"position": [70, 6, 70], "target": [90, 0, 40]})");
        side = drawn(log);
    }
    EXPECT_GT(full.first, 0);
    EXPECT_LT(full.first, 256) << "the tiles behind the camera are culled";
    EXPECT_EQ(lod.first, full.first);
    EXPECT_LT(lod.second, full.second / 2) << "far tiles should be coarser";
    EXPECT_LT(side.first, 64) << "looking out to sea from a corner sees few tiles";
}

// Tiles of different levels meet without cracks: over the clear plugin (deep water, opaque),
// looking across many level changes, no pixel below the horizon shows the background.
TEST(WaterGLTest, LevelsOfDetailLeaveNoCracks) {
    const std::string across = R"({"position": [0, 6, 0], "target": [30, 0, 30], "near": 0.5, "far": 500})";
    const auto clear = render(R"("org.atoll.test.clear": {})", {}, 0.0, across);
    for (const char *model : {"gerstner", "blend"})
        for (const char *lod : {"2", "6"}) {
            const auto im = render(
                k_alone,
                {std::string("water.model=") + model, std::string("water.lod_distance=") + lod, "water.amplitude=0.5"},
                0.7, across);
            size_t background = 0;
            std::string where;
            for (uint32_t y = im.height / 2; y < im.height; ++y)
                for (uint32_t x = 0; x < im.width; ++x) {
                    const size_t i = 4 * (size_t(y) * im.width + x);
                    if (std::abs(im.pixels[i] - clear.pixels[i]) + std::abs(im.pixels[i + 1] - clear.pixels[i + 1]) +
                            std::abs(im.pixels[i + 2] - clear.pixels[i + 2]) <
                        1e-3f) {
                        ++background;
                        where += " (" + std::to_string(x) + ", " + std::to_string(y) + ")";
                    }
                }
            EXPECT_EQ(background, 0u) << model << ", lod_distance " << lod << ": background at" << where;
        }
}

TEST(WaterGLTest, LitByEveryLightAndShadowed) {
    const auto lit = render(k_island);
    expect_finite(lit, "lit");
    EXPECT_GT(differing(lit, render(k_island, {"-lighting.point_light[lagoon]"})), 50u)
        << "the point light's highlight";
    EXPECT_GT(differing(lit, render(k_island, {"lighting.directional_light[sun].shadows=false"})), 30u);
    EXPECT_GT(differing(lit, render(k_island, {"water.specular=0"})), 50u);
    // Shadows looked up per vertex: still shadowed, close to the per-fragment image.
    const auto per_vertex = render(k_island, {"water.shadow_stage=vertex"});
    expect_finite(per_vertex, "shadow_stage vertex");
    EXPECT_GT(differing(per_vertex, render(k_island, {"water.shadow_stage=vertex",
                                                      "lighting.directional_light[sun].shadows=false"})),
              30u);
    EXPECT_GT(differing(lit, per_vertex, 0.005f), 0u);
    EXPECT_LT(differing(lit, per_vertex), 160u * 90u / 50) << "per-vertex shadows differ only at shadow edges";
}

// Each light's direction and falloff per vertex (light_stage vertex): still lit by the point
// light and shadowed by the sun, with per-pixel or per-vertex shadows, and close to the
// per-fragment image.
TEST(WaterGLTest, LightsComputedPerVertexStayLitAndShadowed) {
    const auto lit = render(k_island);
    for (const char *shadows : {"water.shadow_stage=fragment", "water.shadow_stage=vertex"}) {
        const auto per_vertex = render(k_island, {"water.light_stage=vertex", shadows});
        expect_finite(per_vertex, shadows);
        EXPECT_GT(differing(per_vertex,
                            render(k_island, {"water.light_stage=vertex", shadows, "-lighting.point_light[lagoon]"})),
                  50u)
            << shadows;
        EXPECT_GT(differing(per_vertex, render(k_island, {"water.light_stage=vertex", shadows,
                                                          "lighting.directional_light[sun].shadows=false"})),
                  30u)
            << shadows;
        EXPECT_GT(differing(lit, per_vertex, 0.001f), 0u) << shadows << ": not the per-fragment shader";
        EXPECT_LT(differing(lit, per_vertex), 160u * 90u / 50) << shadows;
    }
}

// light_stage vertex with the most lights a specialised variant has (16), every one casting and
// looked up per vertex: where the varyings exceed the driver's limit the terms are computed per
// fragment and the log says so, and either way the image is finite and within 2% of the pixels
// of the per-fragment one.
TEST(WaterGLTest, VertexLightTermsFallBackWhereTheVaryingsDoNotFit) {
    std::string lights = R"("org.atoll.test.clear": {},
      "lighting": {"params": {"shadow_map_size": "512"}, "entities": {"directional_light": [)";
    for (int i = 0; i < 16; ++i)
        lights += std::string(i ? "," : "") + R"({"name": "d)" + std::to_string(i) + R"(", "direction": [)" +
                  std::to_string(0.05 * i - 0.4) + R"(, -1, 0.3], "intensity": 0.1})";
    lights += R"(]}}, "water": {"params": {"level": 0.5}})";
    GLint out = 0, in = 0;
    {
        auto probe = make_host(lights);
        glGetIntegerv(GL_MAX_VERTEX_OUTPUT_COMPONENTS, &out);
        glGetIntegerv(GL_MAX_FRAGMENT_INPUT_COMPONENTS, &in);
    }
    // With the shadows per vertex too: 4 * (2 + 16 + 16) components, over llvmpipe's 128.
    for (const char *shadows : {"water.shadow_stage=vertex"}) {
        const bool fits = 4 * (2 + 16 + 16) <= std::min(out, in);
        std::vector<std::string> logged;
        const auto previous = atl::log::set_sink([&](atl::log::Level, const std::string &m) { logged.push_back(m); });
        const auto per_vertex = render(lights, {"water.light_stage=vertex", shadows});
        atl::log::set_sink(previous);
        expect_finite(per_vertex, shadows);
        const bool said = std::any_of(logged.begin(), logged.end(), [](const std::string &m) {
            return m.find("varying components") != std::string::npos;
        });
        EXPECT_EQ(said, !fits) << shadows << ": limit " << std::min(out, in);
        std::printf("varying components: limit %d, fits %d\n", std::min(out, in), fits);
        EXPECT_LT(differing(per_vertex, render(lights, {shadows})), 160u * 90u / 50) << shadows;
    }
}

// The water is in no shadow map unless cast_shadows asks: the sun's map with the water equals
// the map without it, and with cast_shadows it holds the water's depth too.
TEST(WaterGLTest, CastsShadowsOnlyWhenAsked) {
    auto map_of = [](const std::string &plugins, std::vector<std::string> edits) {
        auto host = make_host(plugins);
        apply_edits(*host, edits);
        host->render_frame(0.5, 0);
        return host->read_resource("shadow.maps", 0);
    };
    const auto dry = map_of(k_dry_island, {});
    EXPECT_EQ(max_difference(dry, map_of(k_island, {})), 0.0f);
    const auto cast = map_of(k_island, {"water.cast_shadows=true"});
    for (float v : cast.pixels) ASSERT_TRUE(std::isfinite(v));
    EXPECT_GT(differing(dry, cast, 1e-4f), 1000u);
}

namespace {
// k_island under the sky instead of the clear plugin: the water reflects the sky's environment
// (the prefiltered cube, through the optional reads) and its ambient is the SH irradiance.
const std::string k_sky_island =
    R"("sky": {"params": {"zenith_color": [0.1, 0.3, 0.78], "horizon_color": [0.75, 0.85, 0.95], "ground_color": [0.2, 0.3, 0.35]}},)" +
    k_island.substr(k_island.find("\"terrain\""));
// Bit-exact on llvmpipe run to run; below the smallest mutation that must fail.
constexpr float k_golden_max = 10.0f;
constexpr double k_golden_mean = 0.1;
const double k_golden_times[] = {0.0, 1.5};
fs::path golden(int k) { return source_dir() / ("plugins/water/tests/golden/water_t" + std::to_string(k) + ".png"); }
} // namespace

TEST(WaterGLTest, MatchesGoldenImagesAtTwoTimes) {
    for (int k = 0; k < 2; ++k) {
        const auto r =
            compare_golden(render(k_sky_island, {}, k_golden_times[k]), golden(k), k_golden_max, k_golden_mean);
        std::printf("t = %g: %s\n", k_golden_times[k], r.message.c_str());
        EXPECT_TRUE(r.pass) << r.message;
    }
    EXPECT_GT(max_difference(render(k_sky_island, {}, k_golden_times[0]), render(k_sky_island, {}, k_golden_times[1])),
              0.05f)
        << "the two goldens should show two states of the animation";
}

TEST(WaterGLTest, GoldensFailWhenTheFeatureBreaks) {
    if (std::getenv("ATOLL_UPDATE_GOLDENS")) GTEST_SKIP();
    const std::vector<std::vector<std::string>> mutations = {
        {"water.model=blend"},
        {"water.steepness=0.3"},
        {"water.wave_count=3"},
        {"water.level=0.8"},
        {"water.shore_fade=2"},
        {"water.clarity=4"},
        {"water.tint_depth=0.5"},
        {"water.fresnel_f0=0.1"},
        {"water.specular=0.5"},
        {"lighting.directional_light[sun].shadows=false"},
        {"-lighting.point_light[lagoon]"},
        {"water.normal_method=finite_differences"},
        {"sky.environment=false"},         // the environment off: the water's own gradient and ambient
        {"water.fresnel_f0=1"},            // Fresnel off: the mirror at every angle
        {"water.roughness=0.3"},           // a rougher level of the cube and broader highlights
        {"sky.zenith_color=0.3,0.3,0.78"}, // the environment follows the sky
    };
    for (int k = 0; k < 2; ++k)
        for (const auto &m : mutations) {
            const auto r = compare_golden(render(k_sky_island, m, k_golden_times[k]), golden(k), k_golden_max,
                                          k_golden_mean, true);
            std::printf("t = %g, mutation %s: %s\n", k_golden_times[k], m[0].c_str(), r.message.c_str());
            EXPECT_FALSE(r.pass) << m[0] << " still matches golden " << k << ": " << r.message;
        }
    // The other time's image must not match either: the goldens pin the animation.
    const auto r =
        compare_golden(render(k_sky_island, {}, k_golden_times[1]), golden(0), k_golden_max, k_golden_mean, true);
    EXPECT_FALSE(r.pass) << r.message;
}

// scenes/water.json as a user renders it: headless, through the CLI, animated by --time, and
// through `atoll stress`.
TEST(WaterGLTest, SceneRendersAndAnimatesThroughTheCli) {
    const fs::path dir = fs::temp_directory_path() / ("atoll-water-cli-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    std::vector<atl::image::Image> frames;
    for (const char *t : {"0", "2.5"}) {
        const fs::path out = dir / (std::string("t") + t + ".png");
        const auto r = run_atoll("render " + (source_dir() / "scenes/water.json").string() + " --size 160x90 --time " +
                                 t + " -o " + out.string() + " --plugin-dir " + plugin_dir().string());
        ASSERT_EQ(r.status, 0) << r.output;
        frames.push_back(atl::image::read_image(out.string()));
    }
    EXPECT_GT(differing(frames[0], frames[1], 0.01f), 200u) << "the water should move between t = 0 and 2.5";
    fs::remove_all(dir);
    // Every loaded plugin's catalogue (sky, terrain, lighting, primitives, water) on this scene.
    const auto r = run_atoll("stress " + (source_dir() / "scenes/water.json").string() +
                             " --case all --size 160x90 --plugin-dir " + plugin_dir().string());
    EXPECT_EQ(r.status, 0) << r.output;
}

// The catalogue (plugins/water/stress.json) on the island scene above, through the runner
// `atoll stress` uses, now and at 1e9 s.
TEST(WaterGLTest, StressCatalogue) {
    auto host = make_host(k_island);
    const auto path = source_dir() / "plugins/water/stress.json";
    std::ifstream in(path);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto cases = atl::metrics::parse_stress_file(text, path.string(), "org.atoll.water", host->settings().camera);
    ASSERT_GE(cases.size(), 30u);
    const atl::metrics::HostSnapshot start(*host);
    for (double time : {0.0, 1e9})
        for (const auto &c : cases) {
            start.restore(*host);
            const auto r = atl::metrics::run_stress_case(*host, c, time);
            EXPECT_TRUE(r.pass) << c.name << " at t = " << time << ": " << r.detail;
        }
}

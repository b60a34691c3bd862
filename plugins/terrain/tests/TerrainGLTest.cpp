// The terrain plugin alone in a test host (with a test plugin that clears the targets): golden
// image, stability cases through real scene files and heightmap files, clean failures.
#include "gl_test_support.hpp"
#include "heightmap.hpp"

#include "image/image.hpp"
#include "metrics/image_metrics.hpp"
#include "metrics/table.hpp"
#include "scene/scene_file.hpp"

#include <glad/gl.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <glm/glm.hpp>

using namespace atl::test;
namespace fs = std::filesystem;

namespace {

fs::path work_dir() {
    const fs::path d = fs::temp_directory_path() / ("atoll-terrain-gl-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
}

// A scene beside which `terrain.heightmap` may sit; `params` is the terrain's JSON params body.
fs::path write_scene(const std::string &name, const std::string &params) {
    const fs::path p = work_dir() / (name + ".json");
    std::ofstream(p) << R"({"atoll_scene": 1, "output": {"width": 160, "height": 90},
      "camera": {"position": [0, 40, 70], "target": [0, 0, 0], "fov_y_degrees": 55},
      "plugins": {"org.atoll.test.clear": {}, "terrain": {"params": {)"
                     << params << "}}}}";
    return p;
}

atl::image::Image render(atl::host::Engine &host, const fs::path &scene) {
    const auto s = atl::scene::load_scene_file(scene.string());
    host.apply_scene(s);
    host.render_frame(0.0, 0);
    return host.read_resource(s.output);
}

size_t bad_pixels(const atl::image::Image &im) {
    size_t n = 0;
    for (float v : im.pixels) n += !std::isfinite(v);
    return n;
}

void write_heightmap(const fs::path &dir, uint32_t w, uint32_t h, const std::string &ext, bool nan_texels) {
    atl::image::Image im;
    im.width = w, im.height = h;
    im.pixels.assign(size_t(w) * h * 4, 1.0f);
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            float *p = im.at(x, y);
            p[0] = p[1] = p[2] = 0.5f + 0.4f * std::sin(0.05f * float(x)) * std::cos(0.3f * float(y));
            if (nan_texels && (x * 7 + y * 3) % 11 == 0) p[0] = NAN;
        }
    const fs::path tmp = dir / ("heightmap" + ext); // the writer picks the format by extension
    atl::image::write_image(tmp.string(), im);
    fs::rename(tmp, dir / "terrain.heightmap");
}

atl::host::HostOptions options() { return isolated_options({plugin_dir(), test_plugin_dir()}); }

} // namespace

TEST(TerrainGLTest, LoadsAloneAndDrawsOverTheClearedTargets) {
    atl::host::Engine host(options());
    const auto image = render(host, write_scene("alone", R"("mesh_resolution": 129, "height_scale": 12)"));
    EXPECT_EQ(bad_pixels(image), 0u);
    // The centre of the view is terrain, not the clear colour (0.3, 0.4, 0.6).
    const float *c = image.at(80, 50);
    EXPECT_GT(std::abs(c[2] - 0.6f) + std::abs(c[0] - 0.3f), 0.05f);
    // clear.fill, terrain.tessellation (finds no tessellation policy and keeps the plain grid;
    // no GL work) and terrain.draw.
    const auto &order = host.compiled_graph().order;
    ASSERT_EQ(order.size(), 3u);
    EXPECT_EQ(host.pass_infos()[order[1].pass].name, "terrain.tessellation");
    EXPECT_EQ(host.pass_infos()[order[2].pass].name, "terrain.draw");
}

const auto k_golden = source_dir() / "plugins/terrain/tests/golden/terrain.png";
const std::string k_golden_params = R"("mesh_resolution": 129, "height_scale": 12)";
// Rasterisation at triangle edges may move by a pixel between llvmpipe versions. Alpha counts:
// the terrain writes it over the cleared target.
constexpr float k_golden_max = 40.0f;
constexpr double k_golden_mean = 0.5;

TEST(TerrainGLTest, MatchesGoldenImage) {
    atl::host::Engine host(options());
    const auto r = compare_golden(render(host, write_scene("golden", k_golden_params)), k_golden, k_golden_max,
                                  k_golden_mean, false, Channels::rgba);
    EXPECT_TRUE(r.pass) << r.message;
}

// The shape, the grid and the shading each show in the golden (the normal methods differ at
// the heightmap's border only, outside this view).
TEST(TerrainGLTest, GoldenFailsWhenAFeatureIsOffOrCoarser) {
    const std::vector<std::string> mutations = {
        R"("mesh_resolution": 129, "height_scale": 10)", // lower hills
        R"("mesh_resolution": 65, "height_scale": 12)",  // a coarser grid
        k_golden_params + R"(, "blend": 0.15)",          // a wider sand-to-grass transition
        k_golden_params + R"(, "sand_level": 0.2)",      // the sand-to-grass boundary moved
        k_golden_params + R"(, "sun_direction": [0.6, 0.6, 0.35])",
        k_golden_params + R"(, "ambient_color": [0.1, 0.1, 0.1])", // less fill light
    };
    for (const auto &m : mutations) {
        atl::host::Engine host(options());
        const auto scene = write_scene("mutated", m);
        const auto r = compare_golden(render(host, scene), k_golden, k_golden_max, k_golden_mean, true, Channels::rgba);
        std::printf("mutation %s: %s\n", m.c_str(), r.message.c_str());
        EXPECT_FALSE(r.pass) << m << " still matches the golden: " << r.message;
    }
}

TEST(TerrainGLTest, StabilityCasesRenderWithoutNaN) {
    struct Case {
        const char *name;
        uint32_t w, h;
        const char *ext;
        bool nans;
        std::string params;
    };
    const Case cases[] = {
        {"scale0", 65, 65, ".png", false, R"("height_scale": 0)"},
        {"scale1e-6", 65, 65, ".png", false, R"("height_scale": 1e-6)"},
        {"scale1e6", 65, 65, ".png", false, R"("height_scale": 1e6)"},
        {"world0", 65, 65, ".png", false, R"("world_size": 0)"},
        {"one", 1, 1, ".png", false, "{}"},
        {"two", 2, 2, ".png", false, R"("normal_method": "seed")"},
        {"wide", 4097, 17, ".png", false, R"("mesh_resolution": 65)"},
        {"nan_exr", 64, 32, ".exr", true, R"("nodata": -9999)"},
        {"tiff", 33, 47, ".tif", false, R"("normal_method": "central_clamp")"},
    };
    for (const auto &c : cases) {
        SCOPED_TRACE(c.name);
        const fs::path dir = work_dir() / c.name;
        fs::create_directories(dir);
        write_heightmap(dir, c.w, c.h, c.ext, c.nans);
        std::string params = std::string(R"("heightmap": "terrain.heightmap", "mesh_resolution": 65)");
        if (c.params != "{}") params = R"("heightmap": "terrain.heightmap", )" + c.params;
        const fs::path scene = dir / "scene.json";
        fs::rename(write_scene(c.name, params), scene);
        atl::host::Engine host(options());
        EXPECT_EQ(bad_pixels(render(host, scene)), 0u);
    }
}

TEST(TerrainGLTest, MissingOrCorruptHeightmapFailsNamingTheFile) {
    for (const char *what : {"missing", "corrupt"}) {
        const fs::path dir = work_dir() / what;
        fs::create_directories(dir);
        if (std::string(what) == "corrupt") std::ofstream(dir / "terrain.heightmap") << "\x89PNG\r\n\x1a\nbroken";
        const fs::path scene = dir / "scene.json";
        fs::rename(write_scene(what, R"("heightmap": "terrain.heightmap")"), scene);
        atl::host::Engine host(options());
        LogCapture log;
        EXPECT_THROW(render(host, scene), std::runtime_error);
        EXPECT_TRUE(log.contains((dir / "terrain.heightmap").string())) << log.all();
    }
}

namespace {

// A scene that outputs the plan-view normals (terrain.normals) of the analytic heightmap. The
// clear plugin is culled (nothing reads scene.color), but the graph checks every pass's inputs
// have a creator before culling, and terrain.draw reads scene.color.
fs::path write_normals_scene(const std::string &name, uint32_t size, const std::string &params) {
    const fs::path p = work_dir() / (name + ".json");
    std::ofstream(p)
        << R"({"atoll_scene": 1, "output": {"width": )" << size << R"(, "height": )" << size
        << R"(, "resource": "terrain.normals"}, "plugins": {"org.atoll.test.clear": {}, "terrain": {"params": {"heightmap": "analytic", )"
        << R"("world_size": 64, "height_scale": 16, )" << params << "}}}}";
    return p;
}

constexpr double k_pi = 3.14159265358979323846;

// Exact normal of the analytic field (as HeightfieldTest has it) at a plan-view pixel centre.
glm::dvec3 exact_normal(uint32_t x, uint32_t y, uint32_t size, double scale) {
    const double u = (x + 0.5) / size, w = (y + 0.5) / size; // row 0 at the top is w = 0
    const double a = 2 * k_pi * (0.8 * u + 0.1), b = 2 * k_pi * 0.6 * w, k = 0.3 * 2 * k_pi * scale / 64.0;
    return glm::normalize(glm::dvec3(-k * 0.8 * std::cos(a) * std::cos(b), 1.0, k * 0.6 * std::sin(a) * std::sin(b)));
}

} // namespace

TEST(TerrainGLTest, NormalsOutputHoldsExactAnalyticNormalsAndMarksTheBorderBand) {
    atl::host::Engine host(options());
    // 33 texels over 128 pixels: the border band (a texel, 1/32 of the width) is 4 pixels wide.
    const auto image = render(host, write_normals_scene("analytic", 128, R"("analytic_size": 33,
      "normal_method": "analytic", "normal_stage": "fragment")"));
    ASSERT_EQ(image.width, 128u);
    double worst = 0;
    for (uint32_t y = 0; y < 128; ++y)
        for (uint32_t x = 0; x < 128; ++x) {
            const float *p = image.at(x, y);
            const glm::dvec3 got(p[0], p[1], p[2]);
            worst = std::max(worst,
                             std::acos(std::min(1.0, glm::dot(got, exact_normal(x, y, 128, 16)) / glm::length(got))) *
                                 180 / k_pi);
            const bool border = x < 4 || y < 4 || x >= 124 || y >= 124;
            ASSERT_EQ(p[3], border ? 0.5f : 1.0f) << x << "," << y;
        }
    // Pixel centres vs. interpolated (u, w): rasterisation puts them within float rounding.
    EXPECT_LT(worst, 0.01);
}

TEST(TerrainGLTest, FragmentAndVertexNormalsMatchTheAnalyticFieldAndQuantisationCosts) {
    atl::host::Engine host(options());
    auto error = [&](const std::string &params) {
        const auto reference = render(host, write_normals_scene("ref", 256, R"("analytic_size": 129,
          "normal_method": "analytic", "normal_stage": "fragment")"));
        const auto test = render(host, write_normals_scene("test", 256, R"("analytic_size": 129, )" + params));
        return atl::metrics::angular_error(test, reference);
    };
    // Float heights: only the differencing error, second order, small.
    for (const char *stage : {"fragment", "vertex"}) {
        SCOPED_TRACE(stage);
        const auto e = error(std::string(R"("analytic_bits": 0, "normal_method": "central", "normal_stage": ")") +
                             stage + R"(", "mesh_resolution": 129)");
        EXPECT_LT(e.interior.mean_deg, 0.1);
        EXPECT_LT(e.border.max_deg, 1.0);
        EXPECT_GT(e.border.pixels, 0u);
        // Clamp-to-edge halves the border slope: far worse there, the same inside.
        const auto c = error(std::string(R"("analytic_bits": 0, "normal_method": "central_clamp", "normal_stage": ")") +
                             stage + R"(", "mesh_resolution": 129)");
        EXPECT_GT(c.border.max_deg, 5 * e.border.max_deg);
        EXPECT_NEAR(c.interior.mean_deg, e.interior.mean_deg, 1e-3);
    }
    // 8-bit terracing is far worse than 16-bit.
    const auto e8 = error(R"("analytic_bits": 8, "normal_method": "central", "normal_stage": "fragment")");
    const auto e16 = error(R"("analytic_bits": 16, "normal_method": "central", "normal_stage": "fragment")");
    EXPECT_GT(e8.interior.mean_deg, 10 * e16.interior.mean_deg);
    // The mesh interpolates: a coarse grid in the vertex stage loses detail the fragment stage keeps.
    const auto coarse = error(R"("analytic_bits": 0, "normal_method": "central", "normal_stage": "vertex",
      "mesh_resolution": 17)");
    EXPECT_GT(coarse.interior.mean_deg, 5 * error(R"("analytic_bits": 0, "normal_method": "central",
      "normal_stage": "fragment", "mesh_resolution": 17)")
                                                .interior.mean_deg);
}

TEST(TerrainGLTest, AnalyticNormalsOnAnotherHeightmapAreRefusedNamingTheFix) {
    atl::host::Engine host(options());
    LogCapture log;
    EXPECT_THROW(render(host, write_scene("analytic_island", R"("normal_method": "analytic")")), std::runtime_error);
    EXPECT_TRUE(log.contains("normal_method analytic is exact only for heightmap analytic")) << log.all();
    EXPECT_TRUE(log.contains("set normal_method to cross_products, central or central_clamp")) << log.all();
}

TEST(TerrainGLTest, ShadedFragmentStageRendersWithoutNaNAndCloseToTheVertexStage) {
    atl::host::Engine host(options());
    const auto vertex = render(host, write_scene("vs", R"("mesh_resolution": 513, "height_scale": 12)"));
    const auto fragment = render(host, write_scene("fs", R"("mesh_resolution": 513, "height_scale": 12,
      "normal_stage": "fragment")"));
    EXPECT_EQ(bad_pixels(fragment), 0u);
    const double rmse = atl::metrics::rmse(vertex, fragment);
    // One vertex per texel: the two differ only between texels, and not by nothing.
    EXPECT_GT(rmse, 0.0);
    EXPECT_LT(rmse, 0.02);
}

TEST(TerrainGLTest, HeightmapOverTheMaximumTextureSizeIsRefusedNamingFileSizeAndLimit) {
    GLint max_size = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
    ASSERT_LT(max_size, 65623);
    const fs::path dir = work_dir() / "wide";
    fs::create_directories(dir);
    write_heightmap(dir, 65623, 1, ".exr", false); // through OpenImageIO
    const fs::path scene = dir / "scene.json";
    fs::rename(write_scene("wide", R"("heightmap": "terrain.heightmap")"), scene);
    atl::host::Engine host(options());
    LogCapture log;
    EXPECT_THROW(render(host, scene), std::runtime_error);
    EXPECT_TRUE(log.contains("heightmap 'scene:terrain.heightmap': 65623x1 texels is over this GL's "
                             "GL_MAX_TEXTURE_SIZE of " +
                             std::to_string(max_size) + "; resample it"))
        << log.all();
}

TEST(TerrainGLTest, HeightmapNamesAFileRelativeToTheSceneFolder) {
    const fs::path dir = work_dir() / "named";
    fs::create_directories(dir / "maps");
    write_heightmap(dir / "maps", 33, 33, ".png", false); // writes maps/terrain.heightmap
    fs::rename(dir / "maps" / "terrain.heightmap", dir / "maps" / "hill.png");
    const fs::path scene = dir / "scene.json";
    fs::rename(write_scene("named", R"("heightmap": "maps/hill.png", "mesh_resolution": 33)"), scene);
    atl::host::Engine host(options());
    LogCapture log;
    const auto named = render(host, scene);
    EXPECT_EQ(bad_pixels(named), 0u);
    EXPECT_TRUE(log.contains("heightmap 'scene:maps/hill.png': 33x33 png")) << log.all();
    EXPECT_EQ(host.string_parameter("org.atoll.terrain", "heightmap"), "maps/hill.png");
    // The same file by --set, and back to the built-in island: a different image.
    host.apply_assignment("terrain.heightmap=island");
    host.render_frame(0.0, 1);
    const auto island = host.read_resource("scene.color");
    EXPECT_GT(atl::metrics::rmse(named, island), 0.01);
    EXPECT_TRUE(log.contains("heightmap 'assets/island.png'")) << log.all();
}

TEST(TerrainGLTest, HeightmapPathsOutsideTheSceneFolderAreRefusedNamingThePath) {
    for (const char *bad : {"../escape.png", "/etc/passwd", "maps/../../escape.png"}) {
        SCOPED_TRACE(bad);
        atl::host::Engine host(options());
        LogCapture log;
        EXPECT_THROW(render(host, write_scene("escape", std::string(R"("heightmap": ")") + bad + "\"")),
                     std::runtime_error);
        EXPECT_TRUE(log.contains(std::string("image path 'scene:") + bad + "' is refused")) << log.all();
    }
    // A control character is refused by the host's parameter store, with line and column.
    atl::host::Engine host(options());
    try {
        render(host, write_scene("control", R"("heightmap": "a\nb.png")"));
        ADD_FAILURE() << "a newline in a string parameter was accepted";
    } catch (const std::exception &e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("terrain.heightmap"), std::string::npos) << what;
        EXPECT_NE(what.find("control character"), std::string::npos) << what;
        EXPECT_NE(what.find("control.json:3:"), std::string::npos) << what;
    }
}

// The sweep as run.sh runs it, small: atoll sweep --metric angle on normals.json writes the
// angle columns, zero for the reference, and sees clamp-to-edge lose at the border.
TEST(TerrainGLTest, SweepWithTheAngleMetricThroughTheCli) {
    const fs::path out = work_dir() / "sweep";
    const std::string scene = (source_dir() / "plugins/terrain/sweep/normals.json").string();
    const auto r = run_atoll("sweep " + scene + " -o " + out.string() +
                             " --size 64x64 --frames 1 --no-plot "
                             "--metric angle --set terrain.analytic_size=33 --set terrain.analytic_bits=0 "
                             "--knob terrain.mesh_resolution=ref:33 --knob terrain.normal_stage=ref:fragment "
                             "--knob terrain.normal_method=ref:analytic,central,central_clamp");
    ASSERT_EQ(r.status, 0) << r.output;
    std::ifstream in(out / "sweep.csv");
    std::stringstream text;
    text << in.rdbuf();
    const auto t = atl::metrics::parse_csv(text.str());
    ASSERT_EQ(t.rows.size(), 3u) << r.output;
    auto num = [&](size_t row, const char *column) { return std::strtod(t.at(row, column).c_str(), nullptr); };
    EXPECT_EQ(t.at(0, "terrain.normal_method"), "analytic");
    EXPECT_EQ(num(0, "angle_interior_max_deg"), 0.0);
    EXPECT_GT(num(0, "angle_interior_pixels"), 0.0);
    EXPECT_GT(num(0, "angle_border_pixels"), 0.0);
    EXPECT_EQ(t.at(1, "terrain.normal_method"), "central");
    EXPECT_GT(num(1, "angle_interior_mean_deg"), 0.0);
    EXPECT_LT(num(1, "angle_interior_mean_deg"), 1.0);
    EXPECT_GT(num(2, "angle_border_mean_deg"), 5 * num(1, "angle_border_mean_deg"));
    EXPECT_EQ(t.at(2, "nan_pixels"), "0");
    EXPECT_FALSE(t.at(1, "terrain.normals:gpu_ms_median").empty());

    const auto bad = run_atoll("sweep " + scene + " -o " + out.string() + " --metric degrees");
    EXPECT_NE(bad.status, 0);
    EXPECT_NE(bad.output.find("--metric expects rgb"), std::string::npos) << bad.output;
}

// The GPU bake against the CPU build of the same GLSL (heightmap.hpp): vertex-stage normals in
// plan view are the baked texels, interpolated across the grid's triangles (a c b, b c e; see
// build_grid), so each pixel is predicted from normal_at on the same heights.
TEST(TerrainGLTest, BakedNormalsMatchTheCpuBuildOfTheSameGlsl) {
    constexpr uint32_t n = 17, size = 96;
    atl::terrain::Heights h;
    h.width = h.height = n;
    for (uint32_t z = 0; z < n; ++z)
        for (uint32_t x = 0; x < n; ++x) // as the plugin's load_analytic makes them, unquantised
            h.values.push_back(atl::glsl::heightfield_analytic(glm::vec2(float(x) / (n - 1), float(z) / (n - 1))));
    atl::host::Engine host(options());
    for (const char *method : {"seed", "central", "central_clamp"}) {
        SCOPED_TRACE(method);
        const auto image = render(host, write_normals_scene("bake", size,
                                                            std::string(R"("analytic_size": 17,
          "analytic_bits": 0, "mesh_resolution": 17, "normal_stage": "vertex", "normal_method": ")") +
                                                                method + "\""));
        const auto m = static_cast<atl::terrain::NormalMethod>(std::string(method) == "seed"      ? 0
                                                               : std::string(method) == "central" ? 1
                                                                                                  : 2);
        auto cpu = [&](int x, int z) { return glm::dvec3(atl::terrain::normal_at(h, x, z, 64.0f, 16.0f, m)); };
        double worst = 0;
        for (uint32_t py = 0; py < size; ++py)
            for (uint32_t px = 0; px < size; ++px) {
                const double su = (px + 0.5) / size * (n - 1), sw = (py + 0.5) / size * (n - 1);
                const int i = int(su), j = int(sw);
                const double fx = su - i, fz = sw - j;
                const glm::dvec3 expected =
                    fx + fz <= 1
                        ? (1 - fx - fz) * cpu(i, j) + fx * cpu(i + 1, j) + fz * cpu(i, j + 1)
                        : (1 - fz) * cpu(i + 1, j) + (1 - fx) * cpu(i, j + 1) + (fx + fz - 1) * cpu(i + 1, j + 1);
                const float *p = image.at(px, py);
                const glm::dvec3 got(p[0], p[1], p[2]), e = glm::normalize(expected);
                worst = std::max(worst, std::atan2(glm::length(glm::cross(got, e)), glm::dot(got, e)) * 180 / k_pi);
            }
        // Float rounding of the interpolation and of the GPU's sin/cos (1e-5 degrees on llvmpipe),
        // far below the methods' differences (degrees at the border).
        EXPECT_LT(worst, 1e-3);
    }
}

// The README's error-against-cost table: plugins/tessellation/sweep/ground.json at each uniform level and
// adaptive setting, its image error (RMSE over RGB, linear) against uniform level 64 and the
// primitives it generates (GL_PRIMITIVES_GENERATED over the whole frame: the shadow map and the
// colour pass). Frame times come from `atoll bench --sync` (plugins/tessellation/sweep/run.sh),
// never from a test. Measuring only: skipped unless ATOLL_TESS_MEASURE is set.
#include "gl_test_support.hpp"

#include "image/image.hpp"
#include "metrics/image_metrics.hpp"
#include "scene/scene_file.hpp"

#include <glad/gl.h>

#include <cstdio>
#include <fstream>
#include <iterator>

using namespace atl::test;

namespace {
struct Measured {
    atl::image::Image image;
    uint64_t primitives = 0;
};

Measured measure(const std::vector<std::string> &assignments, uint32_t width, uint32_t height) {
    atl::host::Host host(isolated_options({plugin_dir(), test_plugin_dir()}));
    auto scene = atl::scene::load_scene_file((source_dir() / "plugins/tessellation/sweep/ground.json").string());
    host.apply_scene(scene);
    // ATOLL_TESS_MEASURE_SET: more assignments for every row, ';'-separated (another surface size).
    if (const char *extra = std::getenv("ATOLL_TESS_MEASURE_SET")) {
        std::string list = extra;
        for (size_t start = 0, end; start < list.size(); start = end + 1) {
            end = list.find(';', start);
            if (end == std::string::npos) end = list.size();
            if (end > start) host.apply_assignment(list.substr(start, end - start));
        }
    }
    for (const auto &a : assignments) host.apply_assignment(a);
    host.settings().width = width;
    host.settings().height = height;
    host.render_frame(0.0, 0); // warm-up: programs compiled, shadow map rendered once
    GLuint query = 0;
    glGenQueries(1, &query);
    glBeginQuery(GL_PRIMITIVES_GENERATED, query);
    host.render_frame(0.0, 1);
    glEndQuery(GL_PRIMITIVES_GENERATED);
    Measured m;
    glGetQueryObjectui64v(query, GL_QUERY_RESULT, &m.primitives);
    glDeleteQueries(1, &query);
    m.image = host.read_resource("scene.color");
    return m;
}
} // namespace

TEST(TessellationMeasureGLTest, ErrorAgainstPrimitives) {
    if (!std::getenv("ATOLL_TESS_MEASURE")) GTEST_SKIP() << "set ATOLL_TESS_MEASURE=1 to measure";
    const uint32_t w = 640, h = 360;
    const auto reference = measure({"tessellation.metric=uniform", "tessellation.max_level=64"}, w, h);
    std::vector<std::vector<std::string>> settings;
    for (int level : {1, 2, 4, 8, 16, 32, 64})
        settings.push_back({"tessellation.metric=uniform", "tessellation.max_level=" + std::to_string(level)});
    for (const char *far_d : {"20", "40", "80", "160", "320"})
        settings.push_back({"tessellation.metric=distance", "tessellation.near=5", std::string("tessellation.far=") + far_d});
    for (const char *target : {"0.5", "1", "2", "4", "8", "16", "32"})
        settings.push_back({"tessellation.metric=screen", std::string("tessellation.target_pixels=") + target});
    for (const char *target : {"0.05", "0.1", "0.2", "0.4", "0.8", "1.6"})
        settings.push_back({"tessellation.metric=deviation", std::string("tessellation.target_pixels=") + target});
    std::printf("setting,primitives,rmse\n");
    for (const auto &s : settings) {
        const auto m = measure(s, w, h);
        std::string name;
        for (const auto &a : s) name += (name.empty() ? "" : " ") + a.substr(a.find('.') + 1);
        std::printf("%s,%llu,%.6f\n", name.c_str(), static_cast<unsigned long long>(m.primitives),
                    atl::metrics::rmse(m.image, reference.image));
    }
}

// The island's terrain tessellated (the report's fragment: tessellation before lighting, quad
// off) against its plain 513 x 513 grid, the full-resolution surface.
TEST(TessellationMeasureGLTest, IslandTerrainAgainstThePlainGrid) {
    if (!std::getenv("ATOLL_TESS_MEASURE")) GTEST_SKIP() << "set ATOLL_TESS_MEASURE=1 to measure";
    const auto island = source_dir() / "scenes/island.json";
    auto frame = [&](const std::string &file, const std::vector<std::string> &assignments) {
        atl::host::Host host(isolated_options({plugin_dir(), test_plugin_dir()}));
        host.apply_scene(atl::scene::load_scene_file(file));
        for (const auto &a : assignments) host.apply_assignment(a);
        host.render_frame(0.0, 0);
        GLuint query = 0;
        glGenQueries(1, &query);
        glBeginQuery(GL_PRIMITIVES_GENERATED, query);
        host.render_frame(0.0, 1);
        glEndQuery(GL_PRIMITIVES_GENERATED);
        Measured m;
        glGetQueryObjectui64v(query, GL_QUERY_RESULT, &m.primitives);
        glDeleteQueries(1, &query);
        m.image = host.read_resource("scene.color");
        return m;
    };
    // The island with "tessellation" inserted before "lighting" (scene files keep key order).
    std::ifstream in(island);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto at = text.find("\"lighting\": {");
    ASSERT_NE(at, std::string::npos);
    text.insert(at, R"("tessellation": {"params": {"quad": false, "partition": "fractional_odd", "max_level": 16}}, )");
    const auto file = std::filesystem::temp_directory_path() / ("atoll-island-tess-" + std::to_string(::getpid()) + ".json");
    std::ofstream(file) << text;
    const auto plain = frame(island.string(), {});
    std::printf("island,setting,primitives,rmse_vs_grid513\nisland,plain grid 513,%llu,0\n",
                static_cast<unsigned long long>(plain.primitives));
    const std::vector<std::vector<std::string>> settings = {
        {"tessellation.metric=uniform", "tessellation.max_level=8"},
        {"tessellation.metric=uniform", "tessellation.max_level=16"},
        {"tessellation.metric=screen", "tessellation.target_pixels=12"},
        {"tessellation.metric=screen", "tessellation.target_pixels=6"},
        {"tessellation.metric=screen", "tessellation.target_pixels=3"},
        {"tessellation.metric=distance", "tessellation.near=20", "tessellation.far=80"},
    };
    for (const auto &s : settings) {
        auto all = s;
        all.push_back("terrain.tess_patches=32");
        const auto m = frame(file.string(), all);
        std::string name;
        for (const auto &a : s) name += (name.empty() ? "" : " ") + a.substr(a.find('.') + 1);
        std::printf("island,%s,%llu,%.6f\n", name.c_str(), static_cast<unsigned long long>(m.primitives),
                    atl::metrics::rmse(m.image, plain.image));
    }
}

// The README's error-against-cost tables as properties: along each metric's quality axis the
// primitives generated (GL_PRIMITIVES_GENERATED over the whole frame: the shadow map and the
// colour pass) grow and the image error (RMSE over RGB, linear) falls. By default a few rows of
// each table at a small size, in seconds; ATOLL_TESS_MEASURE=1 gives the README's every row at its
// size (plugins/tessellation/sweep/run.sh, which adds the frame times from `atoll bench --sync`),
// checked the same way. Frame times are never measured here.
#include "gl_test_support.hpp"

#include "image/image.hpp"
#include "metrics/image_metrics.hpp"
#include "scene/scene_file.hpp"

#include <glad/gl.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

using namespace atl::test;

namespace {
struct Measured {
    atl::image::Image image;
    uint64_t primitives = 0;
};

// The two frames of one row: a warm-up (programs compiled, shadow map rendered once), then the
// measured frame. A host is reused along one metric's rows, which all set the same parameters.
Measured measure(atl::host::Engine &host, const std::vector<std::string> &assignments) {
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
}

std::unique_ptr<atl::host::Engine> ground_host(uint32_t width, uint32_t height) {
    auto host = std::make_unique<atl::host::Engine>(isolated_options({plugin_dir(), test_plugin_dir()}));
    host->apply_scene(atl::scene::load_scene_file((source_dir() / "plugins/tessellation/sweep/ground.json").string()));
    // ATOLL_TESS_MEASURE_SET: more assignments for every row, ';'-separated (another surface size).
    if (const char *extra = std::getenv("ATOLL_TESS_MEASURE_SET")) {
        std::string list = extra;
        for (size_t start = 0, end; start < list.size(); start = end + 1) {
            end = list.find(';', start);
            if (end == std::string::npos) end = list.size();
            if (end > start) host->apply_assignment(list.substr(start, end - start));
        }
    }
    host->settings().width = width;
    host->settings().height = height;
    return host;
}

bool readme_tables() { return std::getenv("ATOLL_TESS_MEASURE") != nullptr; }

std::string label(const std::vector<std::string> &assignments) {
    std::string name;
    for (const auto &a : assignments) name += (name.empty() ? "" : " ") + a.substr(a.find('.') + 1);
    return name;
}

// Rows in order of rising quality: each generates more primitives than the one before and is
// closer to the reference (ties allowed only where both are exact).
// Each row is printed as CSV after `prefix`.
void expect_quality_order(const std::vector<std::vector<std::string>> &rows, const std::vector<Measured> &measured,
                          const atl::image::Image &reference, const char *prefix = "") {
    std::vector<double> error;
    for (size_t k = 0; k < rows.size(); ++k) {
        error.push_back(atl::metrics::rmse(measured[k].image, reference));
        std::printf("%s%s,%llu,%.6f\n", prefix, label(rows[k]).c_str(),
                    static_cast<unsigned long long>(measured[k].primitives), error.back());
        ASSERT_TRUE(std::isfinite(error.back())) << label(rows[k]);
    }
    for (size_t k = 1; k < rows.size(); ++k) {
        EXPECT_GT(measured[k].primitives, measured[k - 1].primitives)
            << label(rows[k]) << " after " << label(rows[k - 1]);
        if (error[k - 1] > 0) {
            EXPECT_LT(error[k], error[k - 1]) << label(rows[k]) << " after " << label(rows[k - 1]);
        }
    }
}
} // namespace

TEST(TessellationMeasureGLTest, ErrorAgainstPrimitives) {
    const bool full = readme_tables();
    const uint32_t w = full ? 640 : 160, h = full ? 360 : 90;
    const int top = full ? 64 : 32;
    const auto reference =
        measure(*ground_host(w, h), {"tessellation.metric=uniform", "tessellation.max_level=" + std::to_string(top)});
    auto uniform = [](int level) {
        return std::vector<std::string>{"tessellation.metric=uniform",
                                        "tessellation.max_level=" + std::to_string(level)};
    };
    auto adaptive = [](const char *metric, const std::string &key, const char *value) {
        return std::vector<std::string>{std::string("tessellation.metric=") + metric,
                                        "tessellation." + key + "=" + value};
    };
    std::vector<std::vector<std::vector<std::string>>> metrics(4);
    for (int level : full ? std::vector<int>{1, 2, 4, 8, 16, 32} : std::vector<int>{1, 4, 16})
        metrics[0].push_back(uniform(level));
    for (const char *far_d :
         full ? std::vector<const char *>{"20", "40", "80", "160", "320"} : std::vector<const char *>{"20", "80"}) {
        auto row = adaptive("distance", "far", far_d);
        row.insert(row.begin() + 1, "tessellation.near=5");
        metrics[1].push_back(row);
    }
    for (const char *t :
         full ? std::vector<const char *>{"32", "16", "8", "4", "2", "1", "0.5"} : std::vector<const char *>{"16", "4"})
        metrics[2].push_back(adaptive("screen", "target_pixels", t));
    for (const char *t : full ? std::vector<const char *>{"1.6", "0.8", "0.4", "0.2", "0.1", "0.05"}
                              : std::vector<const char *>{"1.6", "0.4"})
        metrics[3].push_back(adaptive("deviation", "target_pixels", t));
    std::printf("%ux%u against uniform %d (%llu primitives)\nsetting,primitives,rmse\n", w, h, top,
                static_cast<unsigned long long>(reference.primitives));
    for (const auto &rows : metrics) {
        auto host = ground_host(w, h);
        std::vector<Measured> measured;
        for (const auto &row : rows) {
            measured.push_back(measure(*host, row));
            EXPECT_LT(measured.back().primitives, reference.primitives) << label(row) << ": fewer than the reference";
        }
        expect_quality_order(rows, measured, reference.image);
    }
}

// The island's terrain tessellated (its quad off) against the plain 513 x 513 grid it draws
// with the tessellation plugin disabled, the full-resolution surface: along each metric the error
// falls as the primitives grow, and stays small. By default at 320x180 and two rows per metric;
// ATOLL_TESS_MEASURE=1: the README's rows (uniform 8 and 16 among them) at the scene's size.
TEST(TessellationMeasureGLTest, IslandTerrainAgainstThePlainGrid) {
    const bool full = readme_tables();
    auto island_host = [&] {
        auto host = std::make_unique<atl::host::Engine>(isolated_options({plugin_dir(), test_plugin_dir()}));
        host->apply_scene(atl::scene::load_scene_file((source_dir() / "scenes/island.json").string()));
        if (!full) host->settings().width = 320, host->settings().height = 180;
        host->settings().output = "scene.color"; // the lit scene, before depth of field and tone mapping
        // The whole island from afar, as the bounds below were measured, whatever the scene's
        // own first view.
        auto &camera = host->settings().camera;
        camera.path = {};
        camera.position = {0.0f, 22.0f, 58.0f};
        camera.target = {0.0f, 2.0f, 0.0f};
        host->apply_assignment("tessellation.quad=false");
        return host;
    };
    auto grid = island_host();
    grid->set_enabled("org.atoll.tessellation", false);
    const auto plain = measure(*grid, {});
    std::printf("island,setting,primitives,rmse_vs_grid513\nisland,plain grid 513,%llu,0\n",
                static_cast<unsigned long long>(plain.primitives));
    // One host for every row: each row sets every parameter the metrics read.
    auto uniform = [](const char *level) {
        return std::vector<std::string>{"tessellation.metric=uniform", std::string("tessellation.max_level=") + level};
    };
    auto screen = [](const char *target) {
        return std::vector<std::string>{"tessellation.metric=screen", "tessellation.max_level=16",
                                        std::string("tessellation.target_pixels=") + target};
    };
    std::vector<std::vector<std::vector<std::string>>> metrics = {{uniform("4"), uniform("8")},
                                                                  {screen("12"), screen("3")}};
    if (full) {
        metrics[0].push_back(uniform("16"));
        metrics[1].insert(metrics[1].begin() + 1, screen("6"));
        metrics.push_back({{"tessellation.metric=distance", "tessellation.max_level=16", "tessellation.near=20",
                            "tessellation.far=80"}});
    }
    auto host = island_host();
    for (const auto &rows : metrics) {
        std::vector<Measured> measured;
        for (const auto &row : rows) measured.push_back(measure(*host, row));
        expect_quality_order(rows, measured, plain.image, "island,");
        for (size_t k = 0; k < rows.size(); ++k)
            EXPECT_LT(atl::metrics::rmse(measured[k].image, plain.image), 0.02) << label(rows[k]);
        if (rows[0][0] == "tessellation.metric=screen") {
            EXPECT_LT(measured[0].primitives, plain.primitives / 4) << "12 px triangles against the whole grid";
        }
    }
}

// Buffer resources and optional reads: how a geometry plugin uses a lighting plugin's data
// when one is loaded, and renders without it otherwise.
#include "gl_test_support.hpp"

#include <array>

using namespace atl::test;

namespace {
std::array<float, 4> first_pixel(atl::host::Engine &host) {
    host.settings().width = 4;
    host.settings().height = 4;
    host.render_frame(0.0, 0);
    const auto image = host.read_resource("scene.color");
    return {image.pixels[0], image.pixels[1], image.pixels[2], image.pixels[3]};
}
} // namespace

TEST(ResourceGLTest, OptionalReadWithoutProducerGivesZeroAndRuns) {
    atl::host::Engine host(isolated_options({test_plugin_dir()}));
    host.load_plugins({"org.atoll.test.bufreader"});
    EXPECT_EQ(first_pixel(host), (std::array<float, 4>{1.0f, 0.0f, 0.0f, 1.0f}));
}

TEST(ResourceGLTest, OptionalReadOfBufferSeesProducersData) {
    atl::host::Engine host(isolated_options({test_plugin_dir()}));
    // The reader is loaded first; the graph still runs the writer before it.
    host.load_plugins({"org.atoll.test.bufreader", "org.atoll.test.bufwriter"});
    EXPECT_EQ(first_pixel(host), (std::array<float, 4>{0.25f, 0.5f, 0.75f, 1.0f}));
    const auto &g = host.compiled_graph();
    ASSERT_EQ(g.order.size(), 2u);
    EXPECT_EQ(host.pass_infos()[g.order[0].pass].name, "bufwriter.upload");
    EXPECT_TRUE(g.culled.empty());
}

TEST(ResourceGLTest, DisablingTheProducerFallsBackWithoutRecompilingPlugins) {
    atl::host::Engine host(isolated_options({test_plugin_dir()}));
    host.load_plugins({"org.atoll.test.bufreader", "org.atoll.test.bufwriter"});
    EXPECT_EQ(first_pixel(host)[0], 0.25f);
    host.set_enabled("org.atoll.test.bufwriter", false);
    EXPECT_EQ(first_pixel(host)[0], 1.0f);
}

// A resource sized from a parameter, written by an instanced pass (tests/plugins/layers_plugin.c):
// each instance draws into its own layer of the array, and also into a plain 2D texture, which
// is attached whole; each instance is timed on its own.
TEST(ResourceGLTest, InstancedPassWritesOneLayerEachAndPlainTexturesWhole) {
    LogCapture log;
    atl::host::Engine host(isolated_options({test_plugin_dir()}));
    host.load_plugins({"org.atoll.test.layers"});
    host.settings().width = host.settings().height = 4;
    host.settings().output = "layers.flat";
    host.apply_assignment("org.atoll.test.layers.count=3");
    const auto stats = host.render_frame(0.0, 0);
    ASSERT_EQ(stats.passes.size(), 3u) << log.all();
    for (uint32_t k = 0; k < 3; ++k) {
        EXPECT_EQ(stats.passes[k].name, "layers.fill[" + std::to_string(k) + "]");
        EXPECT_EQ(host.read_resource("layers.maps", k).pixels[0], float(k + 1) / 4) << "layer " << k;
    }
    EXPECT_THROW(host.read_resource("layers.maps", 3), std::runtime_error);
    EXPECT_EQ(host.read_resource("layers.flat").pixels[0], 0.75f); // the last instance's
    // No instances: the pass leaves the graph, and nothing writes the output any more.
    host.apply_assignment("org.atoll.test.layers.count=0");
    try {
        host.render_frame(0.0, 1);
        ADD_FAILURE() << "a pass with 0 instances stayed in the graph";
    } catch (const std::exception &e) {
        EXPECT_NE(std::string(e.what()).find("output 'layers.flat' is not written by any pass"), std::string::npos)
            << e.what();
    }
}

TEST(ResourceGLTest, SizesOverTheGlLimitOrRefusedFailTheFrameNamingWhy) {
    atl::host::Engine host(isolated_options({test_plugin_dir()}));
    host.load_plugins({"org.atoll.test.layers"});
    host.settings().width = host.settings().height = 4;
    host.settings().output = "layers.flat";
    auto frame_error = [&] {
        try {
            host.render_frame(0.0, 0);
        } catch (const std::exception &e) {
            return std::string(e.what());
        }
        return std::string("the frame rendered");
    };
    host.apply_assignment("org.atoll.test.layers.count=100000");
    const std::string error = frame_error();
    EXPECT_NE(error.find("resource 'layers.maps' of plugin 'org.atoll.test.layers': layer count 100000 exceeds "
                         "this GL's GL_MAX_ARRAY_TEXTURE_LAYERS"),
              std::string::npos)
        << error;
    host.apply_assignment("org.atoll.test.layers.count=1");
    host.apply_assignment("org.atoll.test.layers.fail=true");
    EXPECT_EQ(frame_error(), "resource 'layers.maps' of plugin 'org.atoll.test.layers' cannot be sized for this "
                             "frame: layers.maps: fail is set");
}

TEST(ResourceGLTest, OptionalReadOfAnUndeclaredNameWarnsOnceOrFailsWhenStrict) {
    // bufreader optionally reads "absent.thing", which nothing declares and no contract names.
    {
        LogCapture log;
        atl::host::Engine host(isolated_options({test_plugin_dir()}));
        host.load_plugins({"org.atoll.test.bufreader"});
        EXPECT_EQ(first_pixel(host)[0], 1.0f);
        host.set_enabled("org.atoll.test.bufreader", false); // the graph compiles again
        host.set_enabled("org.atoll.test.bufreader", true);
        first_pixel(host);
        size_t warnings = 0;
        for (const auto &line : log.lines())
            warnings += line.find("pass 'bufreader.fill' of plugin 'org.atoll.test.bufreader' optionally reads "
                                  "'absent.thing', which no loaded plugin declares") != std::string::npos;
        EXPECT_EQ(warnings, 1u) << log.all();
    }
    auto options = isolated_options({test_plugin_dir()});
    options.strict_resource_names = true;
    atl::host::Engine strict(options);
    strict.load_plugins({"org.atoll.test.bufreader", "org.atoll.test.bufwriter"});
    try {
        first_pixel(strict);
        FAIL() << "a strict host compiled an unknown optional read";
    } catch (const atl::graph::GraphError &e) {
        EXPECT_NE(std::string(e.what()).find("'absent.thing'"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("--strict"), std::string::npos) << e.what();
    }
}

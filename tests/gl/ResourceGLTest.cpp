// Buffer resources and optional reads: how a geometry plugin uses a lighting plugin's data
// when one is loaded, and renders without it otherwise.
#include "gl_test_support.hpp"

#include <array>

using namespace atl::test;

namespace {
std::array<float, 4> first_pixel(atl::host::Host &host) {
    host.settings().width = 4;
    host.settings().height = 4;
    host.render_frame(0.0, 0);
    const auto image = host.read_resource("scene.color");
    return {image.pixels[0], image.pixels[1], image.pixels[2], image.pixels[3]};
}
} // namespace

TEST(ResourceGLTest, OptionalReadWithoutProducerGivesZeroAndRuns) {
    atl::host::Host host(isolated_options({test_plugin_dir()}));
    host.load_plugins({"org.atoll.test.bufreader"});
    EXPECT_EQ(first_pixel(host), (std::array<float, 4>{1.0f, 0.0f, 0.0f, 1.0f}));
}

TEST(ResourceGLTest, OptionalReadOfBufferSeesProducersData) {
    atl::host::Host host(isolated_options({test_plugin_dir()}));
    // The reader is loaded first; the graph still runs the writer before it.
    host.load_plugins({"org.atoll.test.bufreader", "org.atoll.test.bufwriter"});
    EXPECT_EQ(first_pixel(host), (std::array<float, 4>{0.25f, 0.5f, 0.75f, 1.0f}));
    const auto &g = host.compiled_graph();
    ASSERT_EQ(g.order.size(), 2u);
    EXPECT_EQ(host.pass_infos()[g.order[0].pass].name, "bufwriter.upload");
    EXPECT_TRUE(g.culled.empty());
}

TEST(ResourceGLTest, DisablingTheProducerFallsBackWithoutRecompilingPlugins) {
    atl::host::Host host(isolated_options({test_plugin_dir()}));
    host.load_plugins({"org.atoll.test.bufreader", "org.atoll.test.bufwriter"});
    EXPECT_EQ(first_pixel(host)[0], 0.25f);
    host.set_enabled("org.atoll.test.bufwriter", false);
    EXPECT_EQ(first_pixel(host)[0], 1.0f);
}

// The plugin alone in the SDK's test host: headless, no scene file, no other plugin.
#include "atoll/testhost.hpp"

#include <gtest/gtest.h>

#include <algorithm>

using atl::testhost::TestHost;

namespace {
TestHost make(uint32_t w = 64, uint32_t h = 64) {
    atl::testhost::Options o;
    o.width = w;
    o.height = h;
    return TestHost(HELLO_PLUGIN, o);
}
} // namespace

TEST(HelloGLTest, DeclaresItsParametersAndPass) {
    auto host = make();
    EXPECT_EQ(host.id(), "com.example.hello");
    EXPECT_EQ(host.parameters(), (std::vector<std::string>{"color", "rings"}));
    EXPECT_EQ(host.get("rings"), "4");
    host.render();
    EXPECT_EQ(host.passes(), (std::vector<std::string>{"hello.rings"}));
}

TEST(HelloGLTest, CentreHasTheRingColour) {
    auto host = make();
    host.set("color=0.5,1,0.25");
    host.render();
    EXPECT_EQ(host.live_passes(), (std::vector<std::string>{"hello.rings"}));
    const auto image = host.read();
    ASSERT_EQ(image.width, 64u);
    const float *c = image.at(32, 32); // cos(~0) at the centre: nearly the full colour
    EXPECT_NEAR(c[1], 1.0f, 0.1f);
    EXPECT_NEAR(c[0] / c[1], 0.5f, 1e-3f);
    EXPECT_NEAR(c[2] / c[1], 0.25f, 1e-3f);
}

TEST(HelloGLTest, MoreRingsMeanMoreDarkBands) {
    auto dark_columns = [](TestHost &host) {
        host.render();
        const auto image = host.read();
        int bands = 0;
        bool dark = false;
        for (uint32_t x = image.width / 2; x < image.width; ++x) {
            const bool d = image.at(x, image.height / 2)[0] < 0.5f;
            bands += d && !dark;
            dark = d;
        }
        return bands;
    };
    auto host = make(256, 256);
    host.set("rings=2");
    const int two = dark_columns(host);
    host.set("rings=8");
    EXPECT_EQ(two, 2);
    EXPECT_EQ(dark_columns(host), 8);
}

TEST(HelloGLTest, AnySizeAndManyFrames) {
    auto host = make(17, 5);
    host.render(3);
    const auto image = host.read();
    EXPECT_EQ(image.width, 17u);
    EXPECT_EQ(image.height, 5u);
    const auto f = atl::testhost::finiteness(image);
    EXPECT_EQ(f.nan_pixels + f.inf_pixels, 0u);
    for (const auto &line : host.log()) EXPECT_EQ(line.rfind("error", 0), std::string::npos) << line;
}

TEST(HelloGLTest, RefusesOutOfRangeValuesByName) {
    auto host = make();
    try {
        host.set("rings=0");
        FAIL() << "rings=0 was accepted";
    } catch (const std::runtime_error &e) {
        EXPECT_NE(std::string(e.what()).find("rings"), std::string::npos) << e.what();
    }
    EXPECT_THROW(host.set("no_such=1"), std::runtime_error);
}

TEST(HelloGLTest, StressCasesPass) {
    auto host = make();
    const auto results = host.run_stress();
    EXPECT_GE(results.size(), 8u);
    for (const auto &r : results) EXPECT_TRUE(r.pass) << r.name << ": " << r.detail;
}

TEST(HelloGLTest, PanelDrawsThroughTheWidgetTable) {
    auto host = make();
    EXPECT_EQ(host.panels(), (std::vector<std::string>{"Hello"}));
    EXPECT_EQ(host.draw_panel(0), (std::vector<std::string>{"text rings: 4", "checkbox invert 0"}));
    host.render();
    const float before = host.read().at(32, 32)[0];
    host.draw_panel(0, {{"invert", {1}}}); // the user ticks "invert"
    EXPECT_EQ(host.draw_panel(0).back(), "checkbox invert 1");
    host.render();
    EXPECT_NEAR(host.read().at(32, 32)[0], 1.0f - before, 1e-3f);
}

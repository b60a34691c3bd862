// atoll/testhost.hpp standing in-tree plugins up alone: the canvas it creates for a plugin that
// draws onto the scene, and entities added, edited and removed without a scene file.
#include "atoll/testhost.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace {

using atl::testhost::Image;
using atl::testhost::Options;
using atl::testhost::TestHost;

Options small() {
    Options o;
    o.width = 64;
    o.height = 64;
    o.echo_log = false;
    return o;
}

bool has(const std::vector<std::string> &list, const std::string &item) {
    return std::find(list.begin(), list.end(), item) != list.end();
}

bool black(const Image &image, uint32_t x, uint32_t y) {
    const float *p = image.at(x, y);
    return p[0] == 0.0f && p[1] == 0.0f && p[2] == 0.0f;
}

size_t lit_pixels(const Image &image) {
    size_t n = 0;
    for (uint32_t y = 0; y < image.height; ++y)
        for (uint32_t x = 0; x < image.width; ++x) n += !black(image, x, y);
    return n;
}

// The error a call throws, or "" when it throws none.
template <class F>
std::string error_of(F &&f) {
    try {
        f();
    } catch (const std::runtime_error &e) {
        return e.what();
    }
    return {};
}

TEST(TestHostCanvasGLTest, TerrainAloneDrawsOntoAClearedCanvas) {
    TestHost host(ATOLL_TERRAIN_PLUGIN, small());
    host.render();
    EXPECT_TRUE(has(host.live_passes(), "canvas.color"));
    EXPECT_TRUE(has(host.live_passes(), "canvas.depth"));
    const Image color = host.read();
    host.set_output("scene.depth"); // transient: only the frame's output is kept
    host.render();
    const Image depth = host.read();
    // Where the terrain drew, depth is nearer than the far plane; everywhere else the canvas
    // shows: opaque black at the far plane.
    size_t ground = 0, canvas = 0;
    for (uint32_t y = 0; y < color.height; ++y)
        for (uint32_t x = 0; x < color.width; ++x) {
            const bool far = depth.at(x, y)[0] == 1.0f;
            ASSERT_EQ(far, black(color, x, y)) << "pixel " << x << "," << y;
            if (far) {
                EXPECT_EQ(color.at(x, y)[3], 1.0f) << "pixel " << x << "," << y;
            }
            (far ? canvas : ground)++;
        }
    EXPECT_GT(ground, color.width * color.height / 8);
    EXPECT_GT(canvas, color.width * color.height / 8);
}

TEST(TestHostCanvasGLTest, APluginThatCreatesTheSceneGetsNoCanvas) {
    TestHost host(ATOLL_SKY_PLUGIN, small());
    host.render();
    for (const auto &p : host.passes()) EXPECT_NE(p.rfind("canvas.", 0), 0u) << p;
    EXPECT_GT(lit_pixels(host.read()), 0u);
}

TEST(TestHostCanvasGLTest, WithoutTheCanvasTheMissingCreatorFailsTheFrame) {
    Options o = small();
    o.canvas = false;
    TestHost host(ATOLL_TERRAIN_PLUGIN, o);
    const std::string error = error_of([&] { host.render(); });
    EXPECT_NE(error.find("scene.color"), std::string::npos) << error;
    EXPECT_NE(error.find("no pass creates it"), std::string::npos) << error;
}

TEST(TestHostEntitiesGLTest, AddSetAndRemoveAnEntityOfThePluginUnderTest) {
    TestHost host(ATOLL_PRIMITIVES_PLUGIN, small());
    host.render();
    EXPECT_EQ(lit_pixels(host.read()), 0u) << "no entity yet: the canvas only";

    host.add("box[a]");
    host.render();
    const Image centred = host.read();
    EXPECT_FALSE(black(centred, 32, 32));
    EXPECT_GT(lit_pixels(centred), 0u);

    host.set("box[a].position=3,1,0"); // to the right of the default view's centre
    host.render();
    const Image moved = host.read();
    EXPECT_TRUE(black(moved, 32, 32));
    EXPECT_GT(lit_pixels(moved), 0u);

    host.remove("box[a]");
    host.render();
    EXPECT_EQ(lit_pixels(host.read()), 0u);
}

TEST(TestHostEntitiesGLTest, MistakesNameWhatExists) {
    TestHost host(ATOLL_PRIMITIVES_PLUGIN, small());
    std::string error = error_of([&] { host.add("cube[a]"); });
    EXPECT_NE(error.find("no entity kind 'cube'"), std::string::npos) << error;
    EXPECT_NE(error.find("box, sphere, plane"), std::string::npos) << error;
    host.add("box[a]");
    error = error_of([&] { host.set("box[b].position=0,0,0"); });
    EXPECT_NE(error.find("'b'"), std::string::npos) << error;
    EXPECT_NE(error.find("a"), std::string::npos) << error;
    error = error_of([&] { host.remove("box[b]"); });
    EXPECT_NE(error.find("'b'"), std::string::npos) << error;
}

} // namespace

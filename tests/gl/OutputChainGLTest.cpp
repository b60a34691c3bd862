// The post-processing chain: without an explicit output the frame shows the last stage some
// live pass writes (display.color, then post.color, then scene.color); an explicit output wins;
// display.color is sRGB-encoded already, so the PNG writer stores its bytes unchanged.
#include "gl_test_support.hpp"

#include "image/image.hpp"

#include <fstream>
#include <unistd.h>

using namespace atl::test;
namespace fs = std::filesystem;

namespace {
std::unique_ptr<atl::host::Engine> chain(const std::vector<std::string> &plugins) {
    auto host = std::make_unique<atl::host::Engine>(isolated_options({test_plugin_dir()}));
    host->load_plugins(plugins);
    host->settings().width = 16;
    host->settings().height = 8;
    return host;
}
fs::path temp(const std::string &name) {
    return fs::temp_directory_path() / ("atoll-chain-" + std::to_string(::getpid()) + "-" + name);
}
} // namespace

TEST(OutputChainGLTest, WithoutPostProcessingTheOutputIsSceneColorAsBefore) {
    auto host = chain({"org.atoll.test.clear"});
    host->render_frame(0.0, 0);
    EXPECT_EQ(host->output_resource(), "scene.color");
    const auto image = host->read_resource("");
    EXPECT_FALSE(image.display_encoded);
    EXPECT_EQ(image.pixels, host->read_resource("scene.color").pixels);
    // The PNG is what write_image made of scene.color before the chain existed: sRGB-encoded here.
    const fs::path png = temp("scene.png");
    atl::image::write_image(png.string(), image);
    const auto back = atl::image::read_image(png.string());
    EXPECT_NEAR(back.pixels[0], std::round(atl::image::linear_to_srgb(0.3f) * 255) / 255, 1e-6);
    fs::remove(png);
}

TEST(OutputChainGLTest, TheLastStageOfTheChainIsTheOutput) {
    auto post = chain({"org.atoll.test.clear", "org.atoll.test.chain_post"});
    post->render_frame(0.0, 0);
    EXPECT_EQ(post->output_resource(), "post.color");
    EXPECT_EQ(post->read_resource("").pixels[0], 2.0f);

    auto display = chain({"org.atoll.test.clear", "org.atoll.test.chain_post", "org.atoll.test.chain_display"});
    const auto stats = display->render_frame(0.0, 0);
    EXPECT_EQ(display->output_resource(), "display.color");
    ASSERT_EQ(stats.passes.size(), 3u) << "display.color reads post.color, which keeps its pass alive";
    EXPECT_EQ(stats.passes[1].name, "post.color");
    EXPECT_EQ(stats.passes[2].name, "display.color");
    const auto image = display->read_resource("");
    EXPECT_TRUE(image.display_encoded);
    EXPECT_NE(display->output_texture(), 0u);

    // An explicit output wins over the chain, and culls what it does not need.
    display->settings().output = "scene.color";
    const auto only_scene = display->render_frame(0.0, 1);
    EXPECT_EQ(display->output_resource(), "scene.color");
    EXPECT_EQ(only_scene.passes.size(), 1u);
    EXPECT_EQ(only_scene.culled.size(), 2u);
}

TEST(OutputChainGLTest, DisplayColorIsNotEncodedTwice) {
    auto host = chain({"org.atoll.test.clear", "org.atoll.test.chain_display"});
    host->render_frame(0.0, 0);
    const auto image = host->read_resource("");
    ASSERT_TRUE(image.display_encoded);
    EXPECT_FLOAT_EQ(image.pixels[0], 128.0f / 255.0f);
    const fs::path png = temp("display.png"), exr = temp("display.exr");
    atl::image::write_image(png.string(), image);
    EXPECT_FLOAT_EQ(atl::image::read_image(png.string()).pixels[0], 128.0f / 255.0f) << "byte 128 stays 128";
    // encode_srgb (the golden comparison's first step) leaves it alone too.
    EXPECT_FLOAT_EQ(atl::image::encode_srgb(image).pixels[0], 128.0f / 255.0f);
    // EXR holds linear values: decoded once.
    atl::image::write_image(exr.string(), image);
    EXPECT_NEAR(atl::image::read_image(exr.string()).pixels[0], atl::image::srgb_to_linear(128.0f / 255.0f), 1e-3);
    fs::remove(png);
    fs::remove(exr);
}

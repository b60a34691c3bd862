// A GL error raised while a pass runs fails that pass, with its name, its plugin and the GL
// message; `atoll render` then exits non-zero.
#include "gl_test_support.hpp"

#include <glad/gl.h>

#include <fstream>
#include <unistd.h>

using atl::host::Engine;
using namespace atl::test;

namespace {
std::string render_error(Engine &host) {
    host.settings().width = 8;
    host.settings().height = 4;
    try {
        host.render_frame(0.0, 0);
    } catch (const std::runtime_error &e) {
        return e.what();
    }
    ADD_FAILURE() << "the frame rendered";
    return {};
}
} // namespace

TEST(GlErrorGLTest, ErrorInAPassFailsTheFrameNamingPassPluginAndMessage) {
    LogCapture log;
    Engine host(isolated_options({test_plugin_dir()}));
    host.load_plugins({"org.atoll.test.glerror"});
    const std::string error = render_error(host);
    EXPECT_NE(error.find("pass 'glerror.bind' of plugin 'org.atoll.test.glerror' raised a GL error: "
                         "GL_INVALID_ENUM (0x0500)"),
              std::string::npos)
        << error;
    // The KHR_debug message names the call (Mesa: "GL_INVALID_ENUM in glBindTexture(target)").
    EXPECT_NE(error.find("glBindTexture"), std::string::npos) << error;
    // Drained with the report: the next frame fails the same way, not as an earlier error.
    EXPECT_EQ(render_error(host), error);
}

TEST(GlErrorGLTest, ErrorBeforeAPassIsNotBlamedOnIt) {
    LogCapture log;
    Engine host(isolated_options({test_plugin_dir()}));
    host.load_plugins({"org.atoll.test.clear"});
    glBindTexture(0x1234, 0);
    const std::string error = render_error(host);
    EXPECT_EQ(error.rfind("GL error raised outside any pass, before pass 'clear.fill': GL_INVALID_ENUM", 0), 0u)
        << error;
    EXPECT_EQ(host.render_frame(0.0, 1).passes.size(), 1u);
}

TEST(GlErrorGLTest, RenderExitsNonZeroWithTheMessage) {
    const auto dir = std::filesystem::temp_directory_path();
    const auto scene = dir / ("atoll-glerror-" + std::to_string(getpid()) + ".json");
    const auto out = dir / ("atoll-glerror-" + std::to_string(getpid()) + ".png");
    std::ofstream(scene) << "{\"atoll_scene\": 1, \"plugins\": {\"org.atoll.test.glerror\": {}}}\n";
    const auto r = run_atoll("render " + scene.string() + " -o " + out.string() + " --size 8x4 --plugin-dir " +
                             test_plugin_dir().string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("pass 'glerror.bind' of plugin 'org.atoll.test.glerror' raised a GL error: "
                            "GL_INVALID_ENUM"),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(std::filesystem::exists(out));
    std::filesystem::remove(scene);
}

// The GL state contract (docs/writing-a-plugin.md): a pass or drawable that leaves state
// changed fails the frame, naming itself and the state; one that restores it renders.
TEST(GlErrorGLTest, PassThatLeaksStateFailsNamingTheState) {
    LogCapture log;
    const std::pair<const char *, const char *> cases[] = {
        {"org.atoll.test.leak_blend", "pass 'leak.draw' of plugin 'org.atoll.test.leak_blend' did not leave the GL "
                                      "state as it found it: GL_BLEND enabled (found disabled)"},
        {"org.atoll.test.leak_depth", "pass 'leak.draw' of plugin 'org.atoll.test.leak_depth' did not leave the GL "
                                      "state as it found it: GL_DEPTH_TEST enabled (found disabled)"},
        {"org.atoll.test.leak_drawable", "in pass 'leak.draw': drawable 'leak.shape' of plugin "
                                         "'org.atoll.test.leak_drawable' did not leave the GL state as it found it: "
                                         "GL_CULL_FACE enabled (found disabled)"},
    };
    for (const auto &[id, expected] : cases) {
        Engine host(isolated_options({test_plugin_dir()}));
        host.load_plugins({id});
        const std::string error = render_error(host);
        EXPECT_NE(error.find(expected), std::string::npos) << error;
        // What the pass did restore is not listed.
        if (std::string(id) != "org.atoll.test.leak_blend") {
            EXPECT_EQ(error.find("GL_BLEND"), std::string::npos) << error;
        }
    }
    Engine tidy(isolated_options({test_plugin_dir()}));
    tidy.load_plugins({"org.atoll.test.leak_tidy"});
    tidy.settings().width = 8;
    tidy.settings().height = 4;
    EXPECT_EQ(tidy.render_frame(0.0, 0).passes.size(), 1u);
}

TEST(GlErrorGLTest, FrameStartsFromTheBaselineState) {
    LogCapture log;
    Engine host(isolated_options({test_plugin_dir()}));
    host.load_plugins({"org.atoll.test.leak_tidy"});
    host.settings().width = 8;
    host.settings().height = 4;
    // State left by code outside any pass (a GUI, another renderer) does not reach the passes.
    glEnable(GL_BLEND);
    glEnable(GL_CULL_FACE);
    EXPECT_EQ(host.render_frame(0.0, 0).passes.size(), 1u);
    EXPECT_FALSE(glIsEnabled(GL_BLEND));
    EXPECT_FALSE(glIsEnabled(GL_CULL_FACE));
}

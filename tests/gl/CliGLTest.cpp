// The `atoll` program as users run it: exit codes and messages.
#include "gl_test_support.hpp"

#include "image/image.hpp"

#include <fstream>
#include <unistd.h>

using namespace atl::test;

namespace {
std::filesystem::path temp_path(const std::string &name) {
    return std::filesystem::temp_directory_path() / ("atoll-cli-" + std::to_string(getpid()) + "-" + name);
}

std::string write_scene(const std::string &name, const std::string &text) {
    const auto path = temp_path(name);
    std::ofstream(path) << text;
    return path.string();
}
} // namespace

TEST(CliGLTest, RenderWritesPngAndTimingTable) {
    const auto out = temp_path("sky.png");
    const auto r =
        run_atoll("render " + (source_dir() / "scenes/sky.json").string() + " -o " + out.string() + " --size 64x32");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("sky.gradient"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("GPU ms"), std::string::npos) << r.output;
    const auto image = atl::image::read_image(out.string());
    EXPECT_EQ(image.width, 64u);
    EXPECT_EQ(image.height, 32u);
    std::filesystem::remove(out);
}

TEST(CliGLTest, RenderWritesExr) {
    const auto out = temp_path("sky.exr");
    const auto r =
        run_atoll("render " + (source_dir() / "scenes/sky.json").string() + " -o " + out.string() + " --size 16x8");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(atl::image::read_image(out.string()).width, 16u);
    std::filesystem::remove(out);
}

TEST(CliGLTest, MalformedSceneReportsLineAndColumn) {
    const auto scene =
        write_scene("bad.json", "{\n  \"atoll_scene\": 1,\n  \"plugins\": {\n    \"sky\": {\"params\": {,}}\n  }\n}\n");
    const auto r = run_atoll("render " + scene + " -o " + temp_path("x.png").string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find(scene + ":4:"), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(temp_path("x.png")));
}

TEST(CliGLTest, UnknownPluginIsNamed) {
    const auto scene = write_scene("unknown.json", "{\"atoll_scene\": 1, \"plugins\": {\"skyy\": {}}}\n");
    const auto r = run_atoll("render " + scene + " -o " + temp_path("x.png").string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("plugin 'org.atoll.skyy' not found"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(scene + ":1:"), std::string::npos) << r.output;
}

TEST(CliGLTest, IncompatiblePluginNamesBothAbiVersions) {
    const auto scene = write_scene("abi.json", "{\"atoll_scene\": 1, \"plugins\": {\"org.atoll.test.abi_new\": {}}}\n");
    const auto r = run_atoll("render " + scene + " -o " + temp_path("x.png").string() + " --plugin-dir " +
                             test_plugin_dir().string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("built for Atoll plugin ABI " + std::to_string(ATOLL_ABI_VERSION + 1)), std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("this host supports ABI " + std::to_string(ATOLL_ABI_VERSION)), std::string::npos)
        << r.output;
}

TEST(CliGLTest, SetOverridesAndRangeErrors) {
    const auto sky = (source_dir() / "scenes/sky.json").string();
    auto r = run_atoll("render " + sky + " -o " + temp_path("y.png").string() + " --size 8x8 --set sky.exposure=1000");
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("sky.exposure"), std::string::npos) << r.output;
    r = run_atoll("render " + sky + " -o " + temp_path("y.png").string() + " --size 8x8 --set sky.nothing=1");
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("zenith_color"), std::string::npos) << r.output;
}

TEST(CliGLTest, CheckPluginSurvivesCrashingPlugin) {
    const auto r = run_atoll("check-plugin " + (test_plugin_dir() / "org.atoll.test.crash.so").string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("org.atoll.test.crash.so"), std::string::npos) << r.output;
}

TEST(CliGLTest, CheckPluginDescribesPlugin) {
    const auto r = run_atoll("check-plugin " + (plugin_dir() / "org.atoll.sky.so").string());
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("org.atoll.sky"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("ABI:         " + std::to_string(ATOLL_ABI_VERSION)), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("entity kinds: none"), std::string::npos) << r.output;
}

// A plugin's schema: its parameters and each entity kind with its own.
TEST(CliGLTest, CheckPluginListsParametersAndEntityKinds) {
    const auto r = run_atoll("check-plugin " + (plugin_dir() / "org.atoll.lighting.so").string());
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char *line :
         {"parameters:", "  shadow_map_size", "entity kinds:", "  spot_light (at most 1024)",
          "    outer_angle              float     default 25 in [0, 180]", "  point_light (at most 4096)"})
        EXPECT_NE(r.output.find(line), std::string::npos) << line << "\n" << r.output;
}

TEST(CliGLTest, CheckPluginListsEnumValues) {
    const auto r = run_atoll("check-plugin " + (plugin_dir() / "org.atoll.water.so").string());
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("one of: gerstner, blend"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("one of: analytic, finite_differences"), std::string::npos) << r.output;
}

// --shaders builds the plugin's programs; a shader using the lighting contract's light type
// without its #include fails, naming the file and line, and the include to add.
TEST(CliGLTest, CheckPluginShadersBuildsThePluginsPrograms) {
    const auto r = run_atoll("check-plugin --shaders " + (test_plugin_dir() / "org.atoll.test.shader_lit.so").string());
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("shaders:     2 stage file(s) build"), std::string::npos) << r.output;
}

TEST(CliGLTest, CheckPluginShadersNamesAMissingInclude) {
    const auto r = run_atoll("check-plugin --shaders " +
                             (test_plugin_dir() / "org.atoll.test.shader_missing_include.so").string());
    EXPECT_EQ(r.status, 1) << r.output;
    for (const char *text : {"shaders:     FAILED", "shaders/missing_include.frag:5:",
                             "hint: 'AtollLight' is declared in atoll/lighting.glsl, which this shader does not "
                             "include: add #include \"atoll/lighting.glsl\""})
        EXPECT_NE(r.output.find(text), std::string::npos) << text << "\n" << r.output;
}

// --add and --remove edit a scene's entities from the command line; --set reaches an entity's
// parameter; each names what exists when the target does not.
TEST(CliGLTest, EntitiesFromTheCommandLine) {
    const std::string scene = (source_dir() / "scenes/lighting_spots.json").string();
    const std::string out = (std::filesystem::temp_directory_path() / "atoll-cli-entities.png").string();
    const std::string base = "render " + scene + " -o " + out + " --size 160x90 --set terrain.mesh_resolution=65 ";
    auto r = run_atoll(base + "--add 'lighting.spot_light[new]' --set 'lighting.spot_light[new].shadows=true' "
                              "--remove 'lighting.spot_light[tower]'");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("lighting.shadow[new]"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("lighting.shadow[tower]"), std::string::npos) << r.output;
    r = run_atoll(base + "--set 'lighting.spot_light[nope].color=1,0,0'");
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.output.find("has no entity named 'nope'; its entities: tower, pier, hut"), std::string::npos)
        << r.output;
    r = run_atoll(base + "--add 'lighting.lamp[x]'");
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.output.find("no entity kind 'lamp'; its kinds: directional_light, spot_light, point_light"),
              std::string::npos)
        << r.output;
    r = run_atoll(base + "--add 'lighting.spot_light[pier]'");
    EXPECT_NE(r.output.find("an entity named 'pier' already exists"), std::string::npos) << r.output;
}

TEST(CliGLTest, PluginsListsInstalled) {
    const auto r = run_atoll("plugins");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("org.atoll.sky"), std::string::npos) << r.output;
}

TEST(CliGLTest, UsageErrorsExitTwo) {
    EXPECT_EQ(run_atoll("render").status, 2);
    EXPECT_EQ(run_atoll("frobnicate").status, 2);
    EXPECT_EQ(run_atoll("render x.json -o y.png --size 0x5").status, 2);
}

TEST(CliGLTest, CompareChecksTheLimitsAndWritesTheDifference) {
    atl::image::Image a{4, 2, std::vector<float>(4 * 2 * 4, 0.5f)}, b = a;
    b.at(1, 1)[1] = 0.5f + 6.0f / 255.0f; // one channel of one pixel 6/255 off
    // EXR keeps the values as they are (as half floats), so the difference is 6/255 to 1e-3.
    const auto pa = temp_path("cmp-a.exr"), pb = temp_path("cmp-b.exr"), diff = temp_path("cmp-diff.png");
    atl::image::write_image(pa.string(), a);
    atl::image::write_image(pb.string(), b);
    const std::string both = " " + pa.string() + " " + pb.string();

    auto r = run_atoll("compare" + both + " --max 6.1 --mean 1 --diff " + diff.string());
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("pass"), std::string::npos) << r.output;
    EXPECT_EQ(atl::image::read_image(diff.string()).width, 4u);
    r = run_atoll("compare" + both + " --max 5.9 --mean 1");
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("FAIL"), std::string::npos) << r.output;
    r = run_atoll("compare" + both + " --max 6.1 --mean 0.26"); // 6/255 over 24 values is 0.25/255
    EXPECT_EQ(r.status, 0) << r.output;
    r = run_atoll("compare" + both + " --max 6.1 --mean 0.24");
    EXPECT_EQ(r.status, 1) << r.output;
    r = run_atoll("compare" + both + " --max -1");
    EXPECT_EQ(r.status, 2) << r.output;

    atl::image::write_image(pb.string(), atl::image::Image{2, 2, std::vector<float>(16, 0.5f)});
    r = run_atoll("compare" + both);
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("is 4x2 but"), std::string::npos) << r.output;
    for (const auto &p : {pa, pb, diff}) std::filesystem::remove(p);
}

TEST(CliGLTest, PresetsApplyOverTheSceneAndUnknownOnesAreListed) {
    const auto scene = write_scene("presets.json", R"({
  "atoll_scene": 1,
  "output": {"width": 32, "height": 16},
  "plugins": {"sky": {}},
  "presets": {"dark": {"sky.exposure": 0}, "bad": {"sky.exposure": 1000}}
})");
    const auto out = temp_path("preset.png");
    auto r = run_atoll("render " + scene + " -o " + out.string() + " --preset dark");
    ASSERT_EQ(r.status, 0) << r.output;
    const auto dark = atl::image::read_image(out.string());
    EXPECT_EQ(*std::max_element(dark.pixels.begin(), dark.pixels.begin() + 3), 0.0f); // exposure 0: black
    r = run_atoll("render " + scene + " -o " + out.string() + " --preset nope");
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("no preset 'nope'; its presets: dark, bad"), std::string::npos) << r.output;
    r = run_atoll("render " + scene + " -o " + out.string() + " --preset bad");
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("presets.json:5:68: sky.exposure: 1000 is outside the range"), std::string::npos)
        << r.output;
    std::filesystem::remove(out);
}

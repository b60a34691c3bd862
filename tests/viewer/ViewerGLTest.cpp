// atoll-viewer in a real window (Xvfb in CI), driven as a subprocess: a golden screenshot, the
// GUI drawing over it, a save that loses nothing, and hot reloads of the scene, of a plugin
// library swapped under the running viewer, and of that plugin's shaders.
#include "golden.hpp"
#include "image/image.hpp"
#include "scene/scene_file.hpp"
#include "x_input.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <csignal>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using atl::scene::Json;

namespace {

const fs::path k_source = ATOLL_SOURCE_DIR;
const fs::path k_golden = k_source / "tests/golden/viewer_sky.png";

struct Result {
    int status = -1;
    std::string output;
};

std::string quote(const fs::path &p) { return "'" + p.string() + "'"; }

// A viewer run; `on_line` sees each line of its output as it comes (stdout and stderr merged).
Result run_viewer(const std::string &args, const std::function<void(const std::string &)> &on_line = {}) {
    const std::string command = std::string(ATOLL_VIEWER) + " " + args + " 2>&1";
    FILE *pipe = ::popen(command.c_str(), "r");
    Result r;
    if (!pipe) return r;
    char line[4096];
    while (std::fgets(line, sizeof line, pipe)) {
        r.output += line;
        if (on_line) on_line(line);
    }
    const int status = ::pclose(pipe);
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

std::string read_text(const fs::path &p) {
    std::stringstream s;
    s << std::ifstream(p).rdbuf();
    return s.str();
}

void write_text(const fs::path &p, const std::string &text) { std::ofstream(p) << text; }

// Replaces `target` the way a build does: a new file renamed over the old one.
void swap_in(const fs::path &target, const std::function<void(const fs::path &)> &write_new) {
    const fs::path temp = target.parent_path() / (".swap-" + target.filename().string());
    write_new(temp);
    fs::last_write_time(temp, fs::file_time_type::clock::now());
    fs::rename(temp, target);
}

struct ViewerGLTest : ::testing::Test {
    fs::path dir;
    void SetUp() override {
        const auto *info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir = fs::temp_directory_path() / ("atoll-viewer-test-" + std::to_string(::getpid()) + "-" + info->name());
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    void TearDown() override {
        if (!HasFailure()) fs::remove_all(dir);
        else std::printf("kept %s for inspection\n", dir.c_str());
    }

    // The reload test plugin as a build leaves it: <dir>/plugins/<id>.so beside <id>/shaders.
    fs::path plugin_dir() {
        const fs::path plugins = dir / "plugins";
        fs::create_directories(plugins / "org.atoll.test.reload");
        fs::copy(k_source / "tests/viewer/reload_plugin/shaders", plugins / "org.atoll.test.reload/shaders",
                 fs::copy_options::recursive | fs::copy_options::overwrite_existing);
        fs::copy_file(RELOAD_V1, plugins / "org.atoll.test.reload.so", fs::copy_options::overwrite_existing);
        return plugins;
    }
    fs::path reload_scene() {
        const fs::path scene = dir / "reload.json";
        write_text(scene, R"({
  "atoll_scene": 1,
  "_about": "sky, painted over by the reload test plugin",
  "output": {"width": 96, "height": 64, "_note": "kept"},
  "plugins": {
    "sky": {"params": {"sharpness": 1.5, "_why": "kept"}, "_owner": "me"},
    "org.atoll.test.reload": {"params": {"level": 0.5}}
  },
  "_tail": [1, 2, 3]
})");
        return scene;
    }
};

// The centre pixel of a screenshot, as stored (sRGB-encoded, 0..1).
std::array<float, 3> centre(const fs::path &png) {
    const auto image = atl::image::read_image(png.string());
    const float *p = image.at(image.width / 2, image.height / 2);
    return {p[0], p[1], p[2]};
}

} // namespace

TEST_F(ViewerGLTest, SkyScreenshotMatchesGolden) {
    const fs::path shot = dir / "out.png";
    const auto r = run_viewer(quote(k_source / "scenes/sky.json") +
                              " --frames 5 --size 320x180 --hide-gui --screenshot " + quote(shot));
    ASSERT_EQ(r.status, 0) << r.output;
    const auto image = atl::image::read_image(shot.string());
    ASSERT_EQ(image.width, 320u);
    ASSERT_EQ(image.height, 180u);
    // One 8-bit step (llvmpipe versions round differently), and tiny on average.
    const auto g = atl::test::compare_golden_png(shot, k_golden, 1.5f, 0.1, false, atl::test::Channels::rgba);
    EXPECT_TRUE(g.pass) << g.message;
}

// The screenshot shows the scene as the viewer set it: a parameter changed a little fails it.
TEST_F(ViewerGLTest, SkyScreenshotGoldenFailsWhenTheSkyChanges) {
    const fs::path shot = dir / "mutated.png";
    const auto r =
        run_viewer(quote(k_source / "scenes/sky.json") +
                   " --frames 5 --size 320x180 --hide-gui --set sky.sharpness=1.3 --screenshot " + quote(shot));
    ASSERT_EQ(r.status, 0) << r.output;
    const auto g = atl::test::compare_golden_png(shot, k_golden, 1.5f, 0.1, true, atl::test::Channels::rgba);
    EXPECT_FALSE(g.pass) << "sky.sharpness=1.3 still matches the golden: " << g.message;
}

TEST_F(ViewerGLTest, GuiDrawsPanelsOverTheScene) {
    const fs::path shot = dir / "gui.png";
    const auto r =
        run_viewer(quote(k_source / "scenes/sky.json") + " --frames 3 --size 320x180 --screenshot " + quote(shot));
    ASSERT_EQ(r.status, 0) << r.output;
    const auto g = atl::test::compare_golden_png(shot, k_golden, 1.5f, 0.1, true, atl::test::Channels::rgba);
    EXPECT_GT(g.diff.mean, 5.0 / 255.0) << "the panels should cover much of a small window: " << g.message;
}

TEST_F(ViewerGLTest, SaveRoundTripKeepsUnknownKeysAndOrder) {
    const fs::path plugins = plugin_dir();
    const fs::path scene = reload_scene();
    const Json before = Json::parse(read_text(scene));
    const std::string common = quote(scene) + " --plugin-dir " + quote(plugins) + " --frames 2 --hide-gui --save";
    auto r = run_viewer(common + " --set sky.sharpness=3 --set org.atoll.test.reload.level=0.75"
                                 " --disable org.atoll.test.reload");
    ASSERT_EQ(r.status, 0) << r.output;
    const std::string saved = read_text(scene);
    const Json after = Json::parse(saved);

    auto keys = [](const Json &j) {
        std::vector<std::string> out;
        for (const auto &[k, _] : j.items()) out.push_back(k);
        return out;
    };
    EXPECT_EQ(keys(after), keys(before));
    EXPECT_EQ(after["_about"], before["_about"]);
    EXPECT_EQ(after["_tail"], before["_tail"]);
    EXPECT_EQ(after["output"], before["output"]);
    EXPECT_EQ(after["plugins"]["sky"]["_owner"], "me");
    EXPECT_EQ(after["plugins"]["sky"]["params"]["_why"], "kept");
    EXPECT_EQ(after["plugins"]["sky"]["params"]["sharpness"], 3.0);
    EXPECT_EQ(after["plugins"]["org.atoll.test.reload"]["enabled"], false);
    EXPECT_EQ(after["plugins"]["org.atoll.test.reload"]["params"]["level"], 0.75);
    EXPECT_EQ(keys(after["plugins"]), keys(before["plugins"]));
    EXPECT_FALSE(after.contains("camera")) << "an untouched camera is not written out";
    const auto parsed = atl::scene::load_scene_file(scene.string());
    ASSERT_EQ(parsed.plugins.size(), 2u);
    EXPECT_FALSE(parsed.plugins[1].enabled);

    // Saving again without edits changes nothing; no temporary is left behind.
    r = run_viewer(common);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(read_text(scene), saved);
    for (const auto &e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST_F(ViewerGLTest, SceneReloadsWhenTheFileChanges) {
    const fs::path scene = dir / "sky.json";
    fs::copy_file(k_source / "scenes/sky.json", scene);
    const fs::path shot = dir / "out.png";
    const auto r = run_viewer(
        quote(scene) + " --frames 100000 --quit-after-reloads 1 --hide-gui --size 64x36 --screenshot " + quote(shot),
        [&](const std::string &line) {
            if (line.find("watching for changes") == std::string::npos) return;
            Json doc = Json::parse(read_text(scene));
            doc["plugins"]["sky"]["params"]["exposure"] = 0.0;
            swap_in(scene, [&](const fs::path &p) { write_text(p, doc.dump(2)); });
        });
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("reloaded " + scene.string()), std::string::npos) << r.output;
    const auto c = centre(shot);
    EXPECT_LT(c[0] + c[1] + c[2], 0.01f) << "exposure 0 from the rewritten file should give black";
}

TEST_F(ViewerGLTest, PluginHotReloadKeepsValuesAndRunsTheNewCode) {
    const fs::path plugins = plugin_dir();
    const fs::path library = plugins / "org.atoll.test.reload.so";
    const fs::path shot = dir / "out.png";
    int step = 0;
    const auto r = run_viewer(
        quote(reload_scene()) + " --plugin-dir " + quote(plugins) +
            " --set org.atoll.test.reload.level=0.6 --frames 100000 --quit-after-reloads 2 --hide-gui --screenshot " +
            quote(shot),
        [&](const std::string &line) {
            if (step == 0 && line.find("watching for changes") != std::string::npos) {
                ++step; // a broken build first: the viewer must survive it and say why
                swap_in(library, [](const fs::path &p) { write_text(p, "not a shared library"); });
            } else if (step == 1 && line.find("running without it") != std::string::npos) {
                ++step;
                swap_in(library, [](const fs::path &p) { fs::copy_file(RELOAD_V2, p); });
            }
        });
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(step, 2) << r.output;
    EXPECT_NE(r.output.find("reloaded 'org.atoll.test.reload'"), std::string::npos) << r.output;
    const auto c = centre(shot);
    // Build 2 paints green; 0.6 is the value set before both reloads.
    EXPECT_NEAR(c[0], 0.0f, 1.5f / 255.0f);
    EXPECT_NEAR(c[1], atl::image::linear_to_srgb(0.6f), 1.5f / 255.0f);
}

TEST_F(ViewerGLTest, ShaderHotReloadKeepsOldProgramOnError) {
    const fs::path plugins = plugin_dir();
    const fs::path frag = plugins / "org.atoll.test.reload/shaders/fill.frag";
    const fs::path shot = dir / "out.png";
    const std::string good = read_text(frag);
    int step = 0;
    const auto r = run_viewer(
        quote(reload_scene()) + " --plugin-dir " + quote(plugins) +
            " --frames 100000 --quit-after-reloads 2 --hide-gui --screenshot " + quote(shot),
        [&](const std::string &line) {
            if (step == 0 && line.find("watching for changes") != std::string::npos) {
                ++step;
                swap_in(frag, [&](const fs::path &p) { write_text(p, good + "\nthis does not compile;\n"); });
            } else if (step == 1 && line.find("do not build") != std::string::npos) {
                ++step;
                std::string half = good;
                half.replace(half.find("vec3(1.0)"), 9, "vec3(0.5)");
                swap_in(frag, [&](const fs::path &p) { write_text(p, half); });
            }
        });
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(step, 2) << r.output;
    EXPECT_NE(r.output.find("fill.frag"), std::string::npos) << "the error names the file:\n" << r.output;
    const auto c = centre(shot);
    EXPECT_NEAR(c[0], atl::image::linear_to_srgb(0.25f), 1.5f / 255.0f) << "level 0.5 times the new tint 0.5";
}

// ---------------------------------------------------------------------------------------------
// Entities, edited through --entity-action: the functions the entity panels' buttons call.

namespace {

const char *k_lights_scene = R"({
  "atoll_scene": 1,
  "output": {"width": 64, "height": 36},
  "plugins": {
    "sky": {},
    "lighting": {
      "params": {"shadow_map_size": "512"},
      "entities": {
        "spot_light": [
          {"name": "beach", "_why": "over the sand", "position": [-8, 14, 8], "intensity": 4.0},
          {"name": "tower", "position": [-9, 16, 6], "shadows": true}
        ],
        "point_light": [{"name": "lagoon", "position": [7, 7, 6], "intensity": 3.0}]
      }
    },
    "primitives": {"entities": {"box": [{"name": "box0", "position": [0, 1, 0]}]}}
  }
})";

std::string actions(const std::vector<std::string> &list) {
    std::string out;
    for (const auto &a : list) out += " --entity-action '" + a + "'";
    return out;
}

// The number after `label` in the viewer's output; -1 when absent.
long long number_after(const std::string &output, const std::string &label) {
    const auto at = output.find(label);
    return at == std::string::npos ? -1 : std::atoll(output.c_str() + at + label.size());
}

} // namespace

TEST_F(ViewerGLTest, EntityAddEditRenameDeleteAreSaved) {
    const fs::path scene = dir / "lights.json";
    write_text(scene, k_lights_scene);
    const Json before = Json::parse(read_text(scene));
    auto r = run_viewer(quote(scene) + " --frames 8 --hide-gui --save" +
                        actions({"add lighting.spot_light", "set lighting.spot_light[spot_light 3].intensity=2.5",
                                 "rename lighting.spot_light[beach]=cove",
                                 "rename lighting.spot_light[cove]=spot_light 3", // taken: refused
                                 "set lighting.spot_light[cove].position=[1, 2, 3]",
                                 "duplicate lighting.point_light[lagoon]", "delete lighting.point_light[lagoon]"}));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("an entity named 'spot_light 3' already exists"), std::string::npos) << r.output;
    const std::string saved = read_text(scene);
    const Json after = Json::parse(saved);
    const Json &spots = after["plugins"]["lighting"]["entities"]["spot_light"];
    ASSERT_EQ(spots.size(), 3u) << saved;
    Json cove = before["plugins"]["lighting"]["entities"]["spot_light"][0];
    cove["name"] = "cove";
    cove["position"] = Json::parse("[1.0, 2.0, 3.0]");
    EXPECT_EQ(spots[0], cove) << "the renamed light keeps its object, '_why' and key order included";
    EXPECT_EQ(spots[1], before["plugins"]["lighting"]["entities"]["spot_light"][1]);
    EXPECT_EQ(spots[2].dump(), R"({"name":"spot_light 3","intensity":2.5})");
    // The copy is a new object: "name" first, then the values it took that are not defaults.
    EXPECT_EQ(after["plugins"]["lighting"]["entities"]["point_light"].dump(),
              R"([{"name":"lagoon 2","intensity":3.0,"position":[7.0,7.0,6.0]}])");
    EXPECT_EQ(after["plugins"]["primitives"], before["plugins"]["primitives"]);
    EXPECT_EQ(after["plugins"]["sky"], before["plugins"]["sky"]);

    // Saved again without edits: nothing changes. Renamed again after that save: the light is
    // found under the name the file has now and still keeps its '_why'.
    r = run_viewer(quote(scene) + " --frames 2 --hide-gui --save");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(read_text(scene), saved);
    r = run_viewer(quote(scene) + " --frames 2 --hide-gui --save" + actions({"rename lighting.spot_light[cove]=bay"}));
    ASSERT_EQ(r.status, 0) << r.output;
    const Json bay = Json::parse(read_text(scene))["plugins"]["lighting"]["entities"]["spot_light"][0];
    EXPECT_EQ(bay["name"], "bay");
    EXPECT_EQ(bay["_why"], "over the sand");
}

TEST_F(ViewerGLTest, EntityActionThatIsNoneOfTheFormsIsAUsageError) {
    const fs::path scene = dir / "lights.json";
    write_text(scene, k_lights_scene);
    const auto r = run_viewer(quote(scene) + " --frames 1 --hide-gui" + actions({"paint lighting.spot_light[beach]"}));
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("--entity-action 'paint lighting.spot_light[beach]': unknown verb 'paint'"),
              std::string::npos)
        << r.output;
}

// An entity added or removed every frame, each living two frames (drawn, shadow-casting ones
// included): what plugins hold in GL and what the entity store holds must not grow.
TEST_F(ViewerGLTest, EntityChurnLeaksNoGlObjectsNorMemory) {
    const fs::path scene = dir / "lights.json";
    write_text(scene, k_lights_scene);
    const auto r = run_viewer(quote(scene) + " --frames 2000 --hide-gui --repeat-entity-actions" +
                              actions({"duplicate lighting.spot_light[tower]", "add primitives.box",
                                       "delete lighting.spot_light[tower 2]", "delete primitives.box[box 2]"}));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(r.output.find("refused"), std::string::npos) << r.output;
    EXPECT_EQ(number_after(r.output, "entity actions: "), 500) << r.output;
    const long long gl_first = number_after(r.output, "GL objects held by plugins: ");
    const long long gl_last = number_after(r.output, "after the first, ");
    const long long bytes_first = number_after(r.output, "entity store: ");
    const long long bytes_last = number_after(r.output, "bytes after the first, ");
    std::printf(
        "GL objects held by plugins: %lld after round 1, %lld after round 500; entity store %lld -> %lld bytes\n",
        gl_first, gl_last, bytes_first, bytes_last);
    EXPECT_GT(gl_first, 0) << r.output;
    EXPECT_EQ(gl_last, gl_first) << r.output;
    EXPECT_GT(bytes_first, 0) << r.output;
    EXPECT_EQ(bytes_last, bytes_first) << r.output;
}

TEST_F(ViewerGLTest, PluginHotReloadKeepsEntitiesAndTheirValues) {
    const fs::path plugins = plugin_dir();
    const fs::path library = plugins / "org.atoll.test.reload.so";
    const fs::path scene = reload_scene();
    Json doc = Json::parse(read_text(scene));
    doc["plugins"]["org.atoll.test.reload"]["entities"] =
        Json::parse(R"({"patch": [{"name": "a", "_note": "kept", "size": 2.0, "gain": 3.0}, {"name": "b"}]})");
    write_text(scene, doc.dump(2));
    bool swapped = false;
    const auto r = run_viewer(
        quote(scene) + " --plugin-dir " + quote(plugins) + " --frames 100000 --quit-after-reloads 1 --hide-gui --save" +
            actions({"rename org.atoll.test.reload.patch[a]=c", "set org.atoll.test.reload.patch[b].size=4"}),
        [&](const std::string &line) {
            if (swapped || line.find("watching for changes") == std::string::npos) return;
            swapped = true; // build 2: "patch" without "gain"
            swap_in(library, [](const fs::path &p) { fs::copy_file(RELOAD_V2, p); });
        });
    ASSERT_EQ(r.status, 0) << r.output;
    ASSERT_TRUE(swapped) << r.output;
    EXPECT_NE(r.output.find("reloaded 'org.atoll.test.reload'"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("patch[c].gain"), std::string::npos) << "the warning names what was left out:\n"
                                                                 << r.output;
    const Json patches = Json::parse(read_text(scene))["plugins"]["org.atoll.test.reload"]["entities"]["patch"];
    ASSERT_EQ(patches.size(), 2u) << patches.dump();
    EXPECT_EQ(patches[0]["name"], "c");
    EXPECT_EQ(patches[0]["_note"], "kept") << "renamed before the reload, still found in the file after it";
    EXPECT_EQ(patches[0]["size"], 2.0);
    EXPECT_EQ(patches[1].dump(), R"({"name":"b","size":4.0})");
}

// ---------------------------------------------------------------------------------------------
// Keys and the mouse, sent as X events to the viewer's window (x_input.hpp).

namespace {

std::array<double, 3> camera_position(const Json &scene) {
    const Json &p = scene.at("camera").at("position");
    return {p[0].get<double>(), p[1].get<double>(), p[2].get<double>()};
}

// Runs the viewer on `scene` and calls `script` with the viewer's window once the first frame
// is shown and again after each "saved" line (with the count so far); the script closes the
// window when done. --frames bounds a run whose input went missing.
Result drive_viewer(const fs::path &scene, const std::string &args,
                    const std::function<void(XInput &, int saves)> &script) {
    XInput x;
    int saves = 0;
    bool found = false;
    return run_viewer(quote(scene) + " " + args, [&](const std::string &line) {
        if (line.find("watching for changes") != std::string::npos) {
            found = x.find("atoll-viewer: " + scene.string());
            if (found) script(x, 0);
        } else if (found && line.find("atoll-viewer: saved ") != std::string::npos) {
            script(x, ++saves);
        }
    });
}

} // namespace

// Ctrl+S in fly mode saves and does not fly the camera back, however long S is held; S alone
// does (so the test sees movement when there is some).
TEST_F(ViewerGLTest, CtrlChordNeverMovesTheCamera) {
    const fs::path scene = dir / "sky.json";
    fs::copy_file(k_source / "scenes/sky.json", scene);
    const Json original = Json::parse(read_text(scene));
    std::vector<Json> saved;
    const auto r =
        drive_viewer(scene, "--hide-gui --size 160x90 --frames 2000 --frame-delay 10", [&](XInput &x, int saves) {
            if (saves > 0) saved.push_back(Json::parse(read_text(scene)));
            if (saves == 0) {
                x.tap(XK_Tab); // fly mode
                x.key(XK_Control_L, true);
                x.key(XK_s, true, XInput::k_control);
                XInput::wait_ms(300); // held over many frames
                x.key(XK_s, false, XInput::k_control);
                x.key(XK_Control_L, false, XInput::k_control);
            } else if (saves == 1) {
                x.key(XK_s, true);
                XInput::wait_ms(300);
                x.key(XK_s, false);
                x.ctrl_tap(XK_s);
            } else {
                x.close();
            }
        });
    ASSERT_EQ(r.status, 0) << r.output;
    ASSERT_EQ(saved.size(), 2u) << r.output;
    EXPECT_EQ(camera_position(saved[0]), camera_position(original)) << "Ctrl+S moved the camera:\n" << saved[0].dump(2);
    EXPECT_GT(camera_position(saved[1])[2], camera_position(original)[2] + 0.1) << "S alone flies back:\n"
                                                                                << saved[1].dump(2);
}

// At about 3 frames a second, a key chord and a mouse drag that start and end within one frame
// are still applied: the events are queued, not polled.
TEST_F(ViewerGLTest, SlowFramesLoseNoInput) {
    const fs::path scene = dir / "sky.json";
    fs::copy_file(k_source / "scenes/sky.json", scene);
    const Json original = Json::parse(read_text(scene));
    std::vector<Json> saved;
    const auto r =
        drive_viewer(scene, "--hide-gui --size 160x90 --frames 60 --frame-delay 300", [&](XInput &x, int saves) {
            if (saves > 0) saved.push_back(Json::parse(read_text(scene)));
            if (saves == 0) {
                x.ctrl_tap(XK_s); // press and release inside one frame
            } else if (saves == 1) {
                x.move(80, 45);
                x.button(1, true, 80, 45); // an orbit drag, all inside one frame
                x.move(120, 45, XInput::k_button1);
                x.button(1, false, 120, 45);
                x.ctrl_tap(XK_s);
            } else {
                x.close();
            }
        });
    ASSERT_EQ(r.status, 0) << r.output;
    ASSERT_EQ(saved.size(), 2u) << "a quick Ctrl+S was lost:\n" << r.output;
    EXPECT_EQ(camera_position(saved[0]), camera_position(original));
    EXPECT_NE(camera_position(saved[1]), camera_position(original)) << "the quick drag was lost:\n" << saved[1].dump(2);
}

namespace {

// The keys that type `text` (digits, letters, '-', '.').
void type_text(XInput &x, const std::string &text) {
    for (const char c : text) x.tap(c == '-' ? XK_minus : c == '.' ? XK_period : static_cast<unsigned long>(c));
}

size_t count(const std::string &text, const std::string &what) {
    size_t n = 0;
    for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
}

} // namespace

namespace {

// Types each of `refused` into `field` (opened with --edit-field), Enter after each, then `good`
// and Ctrl+S; returns the viewer's output.
Result type_into_field(const fs::path &scene, const std::string &field, const std::vector<std::string> &refused,
                       const std::string &good) {
    size_t typed = 0;
    XInput x;
    bool found = false;
    int pending = 0; // times the field took the keyboard, not yet answered
    auto next = [&] {
        if (typed < refused.size()) {
            type_text(x, refused[typed++]);
            x.tap(XK_Return);
        } else if (typed++ == refused.size()) {
            type_text(x, good);
            x.tap(XK_Return);
            x.ctrl_tap(XK_s); // applied after the Return, once the field has let the keyboard go
        }
    };
    return run_viewer(quote(scene) + " --size 640x900 --frames 1500 --frame-delay 10 --report-items --edit-field '" +
                          field + "'",
                      [&](const std::string &line) {
                          // The field takes the keyboard while the first frame is drawn; keys
                          // reach the window for sure once that frame is shown, so the first
                          // value waits for it.
                          if (line.find("takes the keyboard") != std::string::npos) ++pending;
                          if (!found && line.find("watching for changes") != std::string::npos)
                              found = x.find("atoll-viewer: " + scene.string());
                          if (!found) return;
                          for (; pending > 0; --pending) next(); // again after each refusal
                          if (line.find("atoll-viewer: saved ") != std::string::npos) x.close();
                      });
}

} // namespace

// Each value typed into a number or vector field that the field cannot take says why, once in
// the log (and under the field); the old value stays until a good one is typed.
TEST_F(ViewerGLTest, RefusedEditsSayWhy) {
    const fs::path scene = dir / "lights.json";
    write_text(scene, k_lights_scene);
    const std::vector<std::pair<std::string, std::string>> refused = {{"abc", "\"abc\" is not a number"},
                                                                      {"-100", "outside the range"},
                                                                      {"nan", "is not a finite number"},
                                                                      {"1e30", "outside the range"}};
    std::vector<std::string> texts;
    for (const auto &[text, why] : refused) texts.push_back(text);
    auto r = type_into_field(scene, "lighting.spot_light[beach].intensity", texts, "2.5");
    ASSERT_EQ(r.status, 0) << r.output;
    for (const auto &[text, why] : refused)
        EXPECT_NE(r.output.find(why), std::string::npos) << why << ":\n" << r.output;
    EXPECT_EQ(count(r.output, "refused: lighting.spot_light.intensity: "), refused.size())
        << "one log line per refusal, naming the field:\n"
        << r.output;
    Json saved = Json::parse(read_text(scene));
    EXPECT_EQ(saved["plugins"]["lighting"]["entities"]["spot_light"][0]["intensity"], 2.5) << r.output;

    // The next run on a copy: its window's title is its own (see WireframeCheckboxCoversModelsAndWater).
    const fs::path again = dir / "lights_again.json";
    fs::copy_file(scene, again);
    r = type_into_field(again, "lighting.spot_light[beach].position", {"1,2", "1,nan,3"}, "1,2,3");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("\"1,2\" is not a vector; expected x,y,z"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("is not a finite 32-bit number"), std::string::npos) << r.output;
    EXPECT_EQ(count(r.output, "refused: lighting.spot_light.position: "), 2u) << r.output;
    saved = Json::parse(read_text(again));
    EXPECT_EQ(saved["plugins"]["lighting"]["entities"]["spot_light"][0]["position"], Json::parse("[1.0, 2.0, 3.0]"))
        << r.output;
}

// Panels from the first frame: a one-frame run with the GUI differs from one without it where
// the main panel (top left) and the timing window (top right) stand.
TEST_F(ViewerGLTest, PanelsShowFromTheFirstFrame) {
    const fs::path gui = dir / "gui.png", bare = dir / "bare.png";
    const std::string common = quote(k_source / "scenes/sky.json") + " --frames 1 --size 320x180 --screenshot ";
    auto r = run_viewer(common + quote(gui));
    ASSERT_EQ(r.status, 0) << r.output;
    r = run_viewer(common + quote(bare) + " --hide-gui");
    ASSERT_EQ(r.status, 0) << r.output;
    const auto a = atl::image::read_image(gui.string()), b = atl::image::read_image(bare.string());
    auto mean_delta = [&](uint32_t x0, uint32_t y0, uint32_t x1, uint32_t y1) {
        double sum = 0;
        for (uint32_t y = y0; y < y1; ++y)
            for (uint32_t x = x0; x < x1; ++x)
                for (int c = 0; c < 3; ++c) sum += std::abs(a.at(x, y)[c] - b.at(x, y)[c]);
        return sum / (3.0 * (x1 - x0) * (y1 - y0));
    };
    EXPECT_GT(mean_delta(12, 12, 100, 40), 0.05) << "no main panel on the first frame";
    EXPECT_GT(mean_delta(a.width - 40, 12, a.width - 12, 30), 0.05) << "no timing window on the first frame";
}

// At the main panel's default width every field of the island's plugins shows its whole label:
// a label too long to stand beside its field goes on its own line (the island has several,
// e.g. sky's haze_height_falloff); none runs past the panel's edge.
TEST_F(ViewerGLTest, LabelsFitThePanel) {
    const auto r = run_viewer(quote(k_source / "scenes/island.json") + " --frames 3 --size 640x900 --report-items");
    ASSERT_EQ(r.status, 0) << r.output;
    const std::string prefix = "atoll-viewer: labels: ";
    const auto last = r.output.rfind(prefix);
    ASSERT_NE(last, std::string::npos) << "no label report:\n" << r.output;
    int beside = 0, own_line = 0, cut = -1;
    ASSERT_EQ(std::sscanf(r.output.c_str() + last + prefix.size(),
                          "%d beside their field, %d on their own line, %d cut", &beside, &own_line, &cut),
              3)
        << r.output;
    EXPECT_EQ(cut, 0) << r.output;
    EXPECT_EQ(r.output.find("is cut at the panel's edge"), std::string::npos) << r.output;
    EXPECT_GT(beside, 50) << "the island's panels were not drawn:\n" << r.output;
    EXPECT_GT(own_line, 0) << "no label needed its own line at the default width:\n" << r.output;
}

// The panel's wireframe checkbox, clicked as a user does, turns the model and the water into
// lines (every drawable follows it, not only the terrain); the sky behind them stays as it was.
TEST_F(ViewerGLTest, WireframeCheckboxCoversModelsAndWater) {
    const fs::path scene = dir / "boxes.json";
    fs::copy_file(k_source / "tests/data/gltf/gltf-samples/Box/Box.gltf", dir / "Box.gltf");
    write_text(scene, R"({
  "atoll_scene": 1,
  "output": {"width": 1000, "height": 600},
  "camera": {"position": [0, 1.2, 2.6], "target": [0, 0, 0], "fov_y_degrees": 60},
  "plugins": {"sky": {}, "water": {"params": {"level": -0.8, "size": 40}},
              "models": {"entities": {"model": [{"name": "box", "file": "Box.gltf"}]}}}
})");
    auto shoot = [&](const std::string &name, bool click) {
        const fs::path shot = dir / (name + ".png");
        // A scene file of its own, so the window's title is this run's, not the last run's,
        // whose window a loaded X server may still hold.
        const fs::path own = dir / (name + ".json");
        fs::copy_file(scene, own, fs::copy_options::overwrite_existing);
        XInput x;
        bool clicked = false;
        int cx = -1, cy = -1;
        // The checkbox is reported while the first frame is drawn; the window is certain to be
        // there only once that frame is shown ("watching for changes"), so the click waits for it.
        const auto r =
            run_viewer(quote(own) + " --frames 40 --frame-delay 10 --report-items --screenshot " + quote(shot),
                       [&](const std::string &line) {
                           std::sscanf(line.c_str(), "atoll-viewer: item 'wireframe' at %d,%d", &cx, &cy);
                           if (click && !clicked && cx >= 0 && line.find("watching for changes") != std::string::npos &&
                               x.find("atoll-viewer: " + own.string())) {
                               x.move(cx, cy);
                               x.button(1, true, cx, cy);
                               x.button(1, false, cx, cy);
                               clicked = true;
                           }
                       });
        EXPECT_EQ(r.status, 0) << r.output;
        EXPECT_EQ(clicked, click) << r.output;
        return atl::image::read_image(shot.string());
    };
    const auto solid = shoot("solid", false), wire = shoot("wire", true);
    ASSERT_EQ(solid.width, wire.width);
    auto delta = [&](uint32_t x0, uint32_t y0, uint32_t x1, uint32_t y1) {
        double sum = 0;
        for (uint32_t y = y0; y < y1; ++y)
            for (uint32_t x = x0; x < x1; ++x)
                for (int c = 0; c < 3; ++c) sum += std::abs(solid.at(x, y)[c] - wire.at(x, y)[c]);
        return sum / (3.0 * (x1 - x0) * (y1 - y0));
    };
    // Right of the main panel (440 pixels wide at x 10): the box at the centre, water below it.
    const double box = delta(470, 250, 530, 330), water = delta(600, 520, 990, 590), sky = delta(600, 60, 990, 120);
    std::printf("mean change: box %.3f, water %.3f, sky %.3f\n", box, water, sky);
    EXPECT_GT(box, 0.05) << "the model stayed solid";
    EXPECT_GT(water, 0.02) << "the water stayed solid";
    EXPECT_LT(sky, 0.01) << "the sky changed";
}

// A message in a panel is wrapped, not cut, and its Copy button puts the whole of it, the
// file:line:column included, on the clipboard.
TEST_F(ViewerGLTest, MessagesCanBeCopiedWhole) {
    const fs::path scene = dir / "sky.json";
    fs::copy_file(k_source / "scenes/sky.json", scene);
    std::string broken = read_text(scene);
    broken.replace(broken.find("\"sharpness\": 1.5"), 16, "\"sharpness\": \"sharp\"");
    XInput x;
    std::string status, copied;
    int step = 0;
    const auto r = run_viewer(quote(scene) + " --size 480x400 --frames 3000 --frame-delay 10 --report-items",
                              [&](const std::string &line) {
                                  const std::string prefix = "atoll-viewer: reloading ";
                                  if (step == 0 && line.find("watching for changes") != std::string::npos) {
                                      ASSERT_TRUE(x.find("atoll-viewer: " + scene.string()));
                                      ++step;
                                      swap_in(scene, [&](const fs::path &p) { write_text(p, broken); });
                                  } else if (step == 1 && line.starts_with(prefix)) {
                                      ++step;
                                      status = line.substr(std::string("atoll-viewer: ").size());
                                      status.pop_back(); // the newline
                                  } else if (step == 2 && line.starts_with("atoll-viewer: item 'status' at ")) {
                                      ++step;
                                      int cx = 0, cy = 0;
                                      std::sscanf(line.c_str(), "atoll-viewer: item 'status' at %d,%d", &cx, &cy);
                                      x.move(cx, cy);
                                      x.button(1, true, cx, cy);
                                      x.button(1, false, cx, cy);
                                      copied = x.clipboard();
                                      x.close();
                                  }
                              });
    ASSERT_EQ(r.status, 0) << r.output;
    ASSERT_EQ(step, 3) << r.output;
    EXPECT_EQ(copied, status);
    EXPECT_NE(copied.find(scene.string() + ":"), std::string::npos) << copied;
    EXPECT_GT(status.size(), 100u) << "a message longer than the panel is wide: " << status;
}

// A model added without a file cannot be drawn: the sky and the box still render, the failure
// is logged once (not every frame), and a save refuses to write a scene `atoll render` would
// refuse, saying why.
TEST_F(ViewerGLTest, BrokenEntityNeverBreaksTheFrame) {
    const fs::path scene = dir / "broken.json";
    write_text(scene, R"({
  "atoll_scene": 1,
  "output": {"width": 64, "height": 36},
  "plugins": {"sky": {}, "primitives": {"entities": {"box": [{"name": "box0", "position": [0, 1, 0]}]}}, "models": {}}
})");
    const std::string before = read_text(scene);
    const fs::path shot = dir / "out.png";
    const auto r = run_viewer(quote(scene) + " --frames 20 --hide-gui --save --screenshot " + quote(shot) +
                              actions({"add models.model"}));
    EXPECT_EQ(r.status, 1) << "the save is refused:\n" << r.output;
    EXPECT_EQ(count(r.output, "model 'model 1' has no file"), 3u)
        << "once in the log, then in the save's refusal and the exit message:\n"
        << r.output;
    EXPECT_EQ(count(r.output, "pass 'models.draw' of plugin 'org.atoll.models' failed; the rest of the frame renders"),
              1u)
        << r.output;
    EXPECT_NE(r.output.find("not saved: the scene would not render"), std::string::npos) << r.output;
    EXPECT_EQ(read_text(scene), before) << "nothing written";
    const auto c = centre(shot);
    EXPECT_GT(c[0] + c[1] + c[2], 0.1f) << "the rest of the frame renders";
}

// The failure is shown under the plugin's header and under the one entity its message names
// ('model 2', added without a file), not under the model that draws ("box", a file of its own).
TEST_F(ViewerGLTest, BrokenEntityIsNamedUnderItsEntity) {
    const fs::path scene = dir / "broken.json";
    fs::copy_file(k_source / "tests/data/gltf/gltf-samples/Box/Box.gltf", dir / "Box.gltf");
    write_text(scene, R"({
  "atoll_scene": 1,
  "output": {"width": 64, "height": 36},
  "plugins": {"sky": {}, "models": {"entities": {"model": [{"name": "box", "file": "Box.gltf"}]}}}
})");
    const auto r =
        run_viewer(quote(scene) + " --frames 20 --size 640x480 --report-items" + actions({"add models.model"}));
    EXPECT_EQ(r.status, 1) << "the last frame rendered without models.draw:\n" << r.output;
    std::set<std::string> items;
    std::istringstream lines(r.output);
    for (std::string line; std::getline(lines, line);) {
        const std::string prefix = "atoll-viewer: item '";
        if (!line.starts_with(prefix)) continue;
        items.insert(line.substr(prefix.size(), line.find('\'', prefix.size()) - prefix.size()));
    }
    std::vector<std::string> under_entities;
    for (const auto &id : items)
        if (id.starts_with("models.model#") && id.ends_with("models.draw")) under_entities.push_back(id);
    EXPECT_TRUE(items.count("models.draw")) << "not under the plugin's header:\n" << r.output;
    EXPECT_EQ(under_entities.size(), 1u) << "under exactly the entity it names:\n" << r.output;
}

// The same rule in `atoll render`: a model with no file is an error by default; --keep-going
// renders the rest and names what it left out.
TEST_F(ViewerGLTest, RenderKeepsGoingPastABrokenEntityWhenAsked) {
    const fs::path scene = dir / "broken.json";
    write_text(scene, R"({
  "atoll_scene": 1,
  "output": {"width": 64, "height": 36},
  "plugins": {"sky": {}, "models": {"entities": {"model": [{"name": "lost"}]}}}
})");
    const fs::path out = dir / "out.png";
    auto render = [&](const std::string &extra) {
        Result r;
        FILE *pipe = ::popen(
            (std::string(ATOLL_CLI) + " render " + quote(scene) + " -o " + quote(out) + extra + " 2>&1").c_str(), "r");
        char line[4096];
        while (pipe && std::fgets(line, sizeof line, pipe)) r.output += line;
        const int status = pipe ? ::pclose(pipe) : -1;
        r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        return r;
    };
    auto r = render("");
    EXPECT_NE(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("model 'lost' has no file"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
    r = render(" --keep-going");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("rendered without pass 'models.draw' (--keep-going): "), std::string::npos) << r.output;
    const auto c = centre(out);
    EXPECT_GT(c[0] + c[1] + c[2], 0.1f) << "the sky renders";
}

// A camera dragged off the scene's path: by default the save keeps the path (the file comes
// back byte for byte, its layout included); with --camera-save pose (the panel's checkbox) it
// writes the pose in its place.
TEST_F(ViewerGLTest, LeavingTheCameraPathKeepsItUnlessThePoseIsAskedFor) {
    const fs::path scene = dir / "path.json";
    const std::string text = R"({
  "atoll_scene": 1,
  "output": {"width": 64,   "height": 36},
  "camera": {"path": {"keys": [{"time": 0, "position": [0, 1.5, 8], "target": [0, 2.5, 0]},
                               {"time": 10, "position": [8, 1.5, 0], "target": [0, 2.5, 0]}]}},
  "plugins": {"sky": {"params": {"sharpness": 1.50}}}
}
)";
    for (const std::string mode : {"path", "pose"}) {
        SCOPED_TRACE(mode);
        write_text(scene, text);
        const auto r =
            drive_viewer(scene, "--hide-gui --size 160x90 --frames 2000 --frame-delay 10 --camera-save " + mode,
                         [&](XInput &x, int saves) {
                             if (saves > 0) return x.close();
                             x.move(80, 45);
                             x.button(1, true, 80, 45);
                             x.move(120, 45, XInput::k_button1);
                             x.button(1, false, 120, 45);
                             x.ctrl_tap(XK_s);
                         });
        ASSERT_EQ(r.status, 0) << r.output;
        const std::string saved = read_text(scene);
        if (mode == "path") {
            EXPECT_EQ(saved, text);
        } else {
            const Json camera = Json::parse(saved)["camera"];
            EXPECT_FALSE(camera.contains("path")) << saved;
            EXPECT_TRUE(camera.contains("position")) << saved;
            EXPECT_NE(saved.find(R"("output": {"width": 64,   "height": 36})"), std::string::npos)
                << "the rest keeps its text:\n"
                << saved;
            EXPECT_NE(saved.find(R"("sharpness": 1.50)"), std::string::npos) << saved;
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Recovery: the journal of unsaved edits.

namespace {

// Starts the viewer with `args` and SIGKILLs it once `kill_after` lines of its output contain
// `marker`; returns what it printed.
std::string run_and_kill(const std::string &args, const std::string &marker, int kill_after) {
    int fds[2];
    if (::pipe(fds) != 0) return "pipe failed";
    const pid_t pid = ::fork();
    if (pid == 0) {
        ::dup2(fds[1], 1);
        ::dup2(fds[1], 2);
        ::close(fds[0]);
        ::execl("/bin/sh", "sh", "-c", ("exec " + std::string(ATOLL_VIEWER) + " " + args).c_str(), nullptr);
        ::_exit(127);
    }
    ::close(fds[1]);
    FILE *out = ::fdopen(fds[0], "r");
    std::string output;
    char line[4096];
    int seen = 0;
    while (std::fgets(line, sizeof line, out)) {
        output += line;
        if (std::string(line).find(marker) != std::string::npos && ++seen == kill_after) {
            ::kill(pid, SIGKILL);
            break;
        }
    }
    std::fclose(out);
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (!WIFSIGNALED(status) || WTERMSIG(status) != SIGKILL) output += "\n(the viewer was not killed)";
    return output;
}

} // namespace

// Edits, then SIGKILL: the next start with --restore brings them back, and saving then writes
// what a save before the crash would have. Without --restore the journal waits for the choice.
TEST_F(ViewerGLTest, KilledViewerRestoresItsUnsavedEdits) {
    const std::vector<std::string> edits = {"set lighting.spot_light[beach].intensity=2.5",
                                            "delete lighting.point_light[lagoon]", "add primitives.box"};
    // What saving the edits writes when nothing crashes.
    const fs::path reference = dir / "reference.json";
    write_text(reference, k_lights_scene);
    auto r = run_viewer(quote(reference) + " --frames 5 --hide-gui --save" + actions(edits));
    ASSERT_EQ(r.status, 0) << r.output;

    const fs::path scene = dir / "lights.json";
    const fs::path journal = dir / ".lights.json.journal";
    write_text(scene, k_lights_scene);
    const std::string output =
        run_and_kill(quote(scene) + " --frames 100000 --hide-gui" + actions(edits), "journaled unsaved edits", 3);
    ASSERT_EQ(output.find("not killed"), std::string::npos) << output;
    ASSERT_TRUE(fs::exists(journal)) << output;
    EXPECT_EQ(read_text(scene), k_lights_scene) << "nothing saved";

    r = run_viewer(quote(scene) + " --frames 2 --hide-gui");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(fs::exists(journal)) << "kept while the prompt is not answered";

    r = run_viewer(quote(scene) + " --frames 2 --hide-gui --restore --save");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("restored the unsaved edits"), std::string::npos) << r.output;
    EXPECT_EQ(read_text(scene), read_text(reference));
    EXPECT_FALSE(fs::exists(journal)) << "a save removes the journal";
}

// The viewer holds the images a scene reads to the same limit as `atoll`, --max-image-pixels
// included: the island's 513x513 heightmap over a limit of 3000 pixels is refused, named, and
// the rest of the frame renders; without the flag it draws.
TEST_F(ViewerGLTest, MaxImagePixelsHoldsTheSceneImages) {
    const fs::path scene = dir / "terrain.json";
    write_text(scene, R"({
  "atoll_scene": 1,
  "output": {"width": 64, "height": 36},
  "camera": {"position": [0, 22, 58], "target": [0, 2, 0]},
  "plugins": {"sky": {}, "terrain": {"params": {"mesh_resolution": 33}}}
})");
    auto r = run_viewer(quote(scene) + " --frames 3 --hide-gui");
    EXPECT_EQ(r.status, 0) << r.output;
    r = run_viewer(quote(scene) + " --frames 3 --hide-gui --max-image-pixels 3000");
    EXPECT_EQ(r.status, 1) << "the last frame rendered without terrain.draw:\n" << r.output;
    EXPECT_NE(r.output.find("declares 513x513 pixels"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("over the limit of 3000 pixels"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("--max-image-pixels"), std::string::npos) << r.output;
    r = run_viewer(quote(scene) + " --frames 3 --max-image-pixels 0");
    EXPECT_EQ(r.status, 2) << r.output;
}

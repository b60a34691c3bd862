// Saving merges edits into the parsed document: unknown keys, key order and untouched values
// survive; the write is atomic.
#include "scene/scene_save.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace atl;
using scene::Json;

namespace {

params::ParamDecl decl(const char *name, atoll_param_type type, atoll_value dflt) {
    params::ParamDecl d;
    d.plugin = "sky";
    d.name = name;
    d.type = type;
    d.default_value = dflt;
    if (type == ATOLL_PARAM_ENUM) d.enum_names = {"low", "high"};
    return d;
}

atoll_value f(double x) { atoll_value v{}; v.f = x; return v; }
atoll_value i(int64_t x) { atoll_value v{}; v.i = x; return v; }
atoll_value v3(float a, float b, float c) { atoll_value v{}; v.v[0] = a; v.v[1] = b; v.v[2] = c; return v; }

const char *k_scene = R"({
  "atoll_scene": 1,
  "_about": "kept",
  "plugins": {
    "_note": {"anything": [1, 2]},
    "sky": {
      "_comment": "also kept",
      "params": {"sharpness": 1.5, "_mine": true, "zenith_color": [0.1, 0.3, 0.78]}
    }
  },
  "camera": {"target": [0, 2.5, 0], "position": [0, 1.5, 8]}
})";

struct SceneSaveTest : ::testing::Test {
    params::ParamDecl sharp = decl("sharpness", ATOLL_PARAM_FLOAT, f(1.0));
    params::ParamDecl zenith = decl("zenith_color", ATOLL_PARAM_COLOR, v3(0, 0, 1));
    params::ParamDecl quality = decl("quality", ATOLL_PARAM_ENUM, i(0));
    Json doc = Json::parse(k_scene);

    scene::PluginState sky(double sharpness, atoll_value z, int64_t q) {
        return {"sky", true, {{&sharp, f(sharpness)}, {&zenith, z}, {&quality, i(q)}}};
    }
    static std::vector<std::string> keys(const Json &j) {
        std::vector<std::string> out;
        for (const auto &[k, _] : j.items()) out.push_back(k);
        return out;
    }
};

} // namespace

TEST_F(SceneSaveTest, UnchangedStateLeavesTheDocumentAsItWas) {
    scene::SceneState s;
    s.plugins.push_back(sky(1.5, v3(0.1f, 0.3f, 0.78f), 0));
    EXPECT_EQ(scene::merge_state(doc, s), doc);
    EXPECT_EQ(scene::dump_scene(scene::merge_state(doc, s)), scene::dump_scene(doc));
}

TEST_F(SceneSaveTest, ChangedValuesReplacedInPlaceNewOnesAppended) {
    scene::SceneState s;
    s.plugins.push_back(sky(3.0, v3(0.1f, 0.3f, 0.78f), 1));
    const Json out = scene::merge_state(doc, s);
    const Json &params = out["plugins"]["sky"]["params"];
    EXPECT_EQ(params["sharpness"], 3.0);
    EXPECT_EQ(params["quality"], "high"); // enums by name
    EXPECT_EQ(keys(params), (std::vector<std::string>{"sharpness", "_mine", "zenith_color", "quality"}));
    EXPECT_EQ(params["zenith_color"], doc["plugins"]["sky"]["params"]["zenith_color"]); // as written
    EXPECT_EQ(out["_about"], "kept");
    EXPECT_EQ(out["plugins"]["_note"], doc["plugins"]["_note"]);
    EXPECT_EQ(out["plugins"]["sky"]["_comment"], "also kept");
    EXPECT_EQ(keys(out), keys(doc));
    EXPECT_EQ(keys(out["plugins"]), keys(doc["plugins"]));
}

TEST_F(SceneSaveTest, FloatsAreWrittenShortest) {
    scene::SceneState s;
    s.plugins.push_back(sky(1.5, v3(0.2f, 0.3f, 0.7f), 0));
    const std::string text = scene::dump_scene(scene::merge_state(doc, s));
    EXPECT_NE(text.find("0.2,"), std::string::npos) << text;
    EXPECT_EQ(text.find("0.2000000"), std::string::npos) << text;
}

TEST_F(SceneSaveTest, EnabledFlagWrittenWhenOffOrAlreadyPresent) {
    scene::SceneState s;
    s.plugins.push_back(sky(1.5, v3(0.1f, 0.3f, 0.78f), 0));
    s.plugins.back().enabled = false;
    Json out = scene::merge_state(doc, s);
    EXPECT_EQ(out["plugins"]["sky"]["enabled"], false);
    s.plugins.back().enabled = true;
    out = scene::merge_state(out, s);
    EXPECT_EQ(out["plugins"]["sky"]["enabled"], true); // present: kept and updated
}

TEST_F(SceneSaveTest, PluginsAbsentFromTheFileAddedOnlyWhenNotDefault) {
    params::ParamDecl level = decl("level", ATOLL_PARAM_INT, i(4));
    level.plugin = "terrain";
    scene::SceneState s;
    s.plugins.push_back({"terrain", true, {{&level, i(4)}}});
    EXPECT_FALSE(scene::merge_state(doc, s)["plugins"].contains("terrain"));
    s.plugins.back().params[0].value = i(7);
    const Json out = scene::merge_state(doc, s);
    EXPECT_EQ(out["plugins"]["terrain"]["params"]["level"], 7);
    EXPECT_EQ(keys(out["plugins"]).back(), "terrain");
}

TEST_F(SceneSaveTest, CameraMergedKeepingKeyOrder) {
    scene::SceneState s;
    scene::Camera c;
    c.position = {0, 1.5f, 8};
    c.target = {1, 2, 3};
    s.camera = c;
    const Json out = scene::merge_state(doc, s);
    EXPECT_EQ(out["camera"]["target"], Json::parse("[1.0, 2.0, 3.0]"));
    EXPECT_EQ(out["camera"]["position"], doc["camera"]["position"]);
    EXPECT_EQ(keys(out["camera"]), (std::vector<std::string>{"target", "position"})); // defaults not added
}

TEST_F(SceneSaveTest, MergedDocumentStillParses) {
    scene::SceneState s;
    s.plugins.push_back(sky(2.0, v3(0.5f, 0.5f, 0.5f), 1));
    s.plugins.back().enabled = false;
    const auto parsed = scene::parse_scene(scene::dump_scene(scene::merge_state(doc, s)), "merged.json");
    ASSERT_EQ(parsed.plugins.size(), 1u);
    EXPECT_FALSE(parsed.plugins[0].enabled);
    EXPECT_EQ(parsed.plugins[0].params["sharpness"], 2.0);
}

TEST(SceneSaveFileTest, AtomicWriteReplacesAndLeavesNoTemporary) {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("atoll-scene-save-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const fs::path file = dir / "scene.json";
    { std::ofstream(file) << "old"; }
    fs::permissions(file, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
    scene::write_scene_file(file.string(), "{\"new\": 1}\n");
    std::stringstream text;
    text << std::ifstream(file).rdbuf();
    EXPECT_EQ(text.str(), "{\"new\": 1}\n");
    EXPECT_EQ(fs::status(file).permissions() & fs::perms::all,
              fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1); // no temp left

    // A write that cannot happen names the file and keeps nothing half-written.
    try {
        scene::write_scene_file((dir / "missing" / "x.json").string(), "{}");
        FAIL() << "expected SceneError";
    } catch (const scene::SceneError &e) {
        EXPECT_NE(std::string(e.what()).find("missing/x.json"), std::string::npos) << e.what();
    }
    fs::remove_all(dir);
}

TEST_F(SceneSaveTest, StringParametersAreSavedAsTextAndOnlyWhenChanged) {
    params::ParamDecl map = decl("heightmap", ATOLL_PARAM_STRING, {});
    map.default_string = "island";
    scene::SceneState s;
    scene::PluginState terrain{"terrain", true, {{&map, {}, "island"}}};
    s.plugins.push_back(terrain);
    EXPECT_EQ(scene::merge_state(doc, s), doc); // at its default: not added
    s.plugins[0].params[0].text = "maps/hill.png";
    Json out = scene::merge_state(doc, s);
    EXPECT_EQ(out["plugins"]["terrain"]["params"]["heightmap"], "maps/hill.png");
    // Already in the file with that text: untouched; with another: replaced.
    EXPECT_EQ(scene::merge_state(out, s), out);
    s.plugins[0].params[0].text = "other.exr";
    EXPECT_EQ(scene::merge_state(out, s)["plugins"]["terrain"]["params"]["heightmap"], "other.exr");
}

// Saving merges edits into the parsed document: unknown keys, key order and untouched values
// survive; the write is atomic.
#include "scene/scene_save.hpp"

#include <gtest/gtest.h>

#include <deque>
#include <filesystem>
#include <fstream>
#include <optional>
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

atoll_value f(double x) {
    atoll_value v{};
    v.f = x;
    return v;
}
atoll_value i(int64_t x) {
    atoll_value v{};
    v.i = x;
    return v;
}
atoll_value v3(float a, float b, float c) {
    atoll_value v{};
    v.v[0] = a;
    v.v[1] = b;
    v.v[2] = c;
    return v;
}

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

// ---------------------------------------------------------------------------------------------
// Entities

namespace {

std::string read_file(const std::filesystem::path &p) {
    std::stringstream s;
    s << std::ifstream(p).rdbuf();
    return s.str();
}

// Declarations guessed from the values a scene file gives, so the round trips below run on the
// real scenes without a GL host (tests/gl/SceneSaveGLTest.cpp does the same with the plugins'
// own declarations). Defaults are values no scene uses, so a state that puts a default where the
// file had nothing must not add it.
struct InferredKinds {
    std::deque<params::ParamDecl> decls; // stable addresses for ParamState::decl

    const params::ParamDecl &decl_for(const std::string &plugin, const std::string &name, const Json &value) {
        for (const auto &d : decls)
            if (d.plugin == plugin && d.name == name) return d;
        atoll_param_type type = ATOLL_PARAM_FLOAT;
        if (value.is_boolean()) type = ATOLL_PARAM_BOOL;
        else if (value.is_array()) type = ATOLL_PARAM_VEC3;
        else if (value.is_string()) type = ATOLL_PARAM_STRING;
        auto &d = decls.emplace_back(decl(name.c_str(), type, v3(-123, -123, -123)));
        d.plugin = plugin;
        if (type == ATOLL_PARAM_FLOAT) d.default_value = f(-123);
        if (type == ATOLL_PARAM_BOOL) d.default_value = i(0);
        return d;
    }

    // The state a host would hold after loading `document`, entity kinds only.
    scene::SceneState state(const Json &document) {
        scene::SceneState s;
        for (const auto &[plugin, entry] : document["plugins"].items()) {
            if (!entry.contains("entities")) continue;
            scene::PluginState p{plugin, true, {}};
            // Every key any entity of a kind has is a parameter of every entity of the kind.
            for (const auto &[kind, list] : entry["entities"].items()) {
                const std::string owner = plugin + "." + kind;
                for (const auto &item : list)
                    for (const auto &[key, value] : item.items())
                        if (key != "name") decl_for(owner, key, value);
                scene::KindState k{kind};
                for (const auto &item : list) {
                    scene::EntityState e{item["name"], item["name"]};
                    for (const auto &d : decls) {
                        if (d.plugin != owner) continue;
                        scene::ParamState v{&d, d.default_value};
                        if (item.contains(d.name)) {
                            if (d.type == ATOLL_PARAM_STRING) v.text = item[d.name];
                            else v.value = params::from_json(d, item[d.name]);
                        }
                        e.values.push_back(v);
                    }
                    k.entities.push_back(std::move(e));
                }
                p.kinds.push_back(std::move(k));
            }
            s.plugins.push_back(std::move(p));
        }
        return s;
    }
};

const char *k_lights = R"({
  "atoll_scene": 1,
  "plugins": {
    "lighting": {
      "params": {"pcf_radius": 1},
      "entities": {
        "_note": "kept",
        "spot_light": [
          {"name": "beach", "_why": "over the sand", "intensity": 4.0, "position": [-8, 14, 8]},
          {"name": "hut", "position": [0, 9, -10], "shadows": true}
        ]
      }
    }
  }
})";

struct SceneSaveEntitiesTest : ::testing::Test {
    params::ParamDecl intensity = decl("intensity", ATOLL_PARAM_FLOAT, f(1.0));
    params::ParamDecl position = decl("position", ATOLL_PARAM_VEC3, v3(0, 0, 0));
    params::ParamDecl shadows = decl("shadows", ATOLL_PARAM_BOOL, i(0));
    Json doc = Json::parse(k_lights);

    scene::EntityState light(const std::string &name, const std::string &loaded, double power, atoll_value where,
                             bool shadow) {
        return {name, loaded, {{&intensity, f(power)}, {&position, where}, {&shadows, i(shadow)}}};
    }
    // The state matching k_lights.
    scene::SceneState state() {
        scene::SceneState s;
        s.plugins.push_back(
            {"lighting",
             true,
             {},
             {{"spot_light",
               {light("beach", "beach", 4, v3(-8, 14, 8), false), light("hut", "hut", 1, v3(0, 9, -10), true)}}}});
        return s;
    }
    std::vector<scene::EntityState> &spots(scene::SceneState &s) { return s.plugins[0].kinds[0].entities; }
    static std::vector<std::string> keys(const Json &j) {
        std::vector<std::string> out;
        for (const auto &[k, _] : j.items()) out.push_back(k);
        return out;
    }
};

} // namespace

TEST_F(SceneSaveEntitiesTest, UnchangedEntitiesLeaveTheDocumentAsItWas) {
    EXPECT_EQ(scene::merge_state(doc, state()), doc);
}

TEST_F(SceneSaveEntitiesTest, EditedValueReplacedAndNothingElseChanges) {
    auto s = state();
    spots(s)[1].values[1].value = v3(1, 2, 3);
    Json expected = doc;
    expected["plugins"]["lighting"]["entities"]["spot_light"][1]["position"] = Json::parse("[1.0, 2.0, 3.0]");
    EXPECT_EQ(scene::merge_state(doc, s), expected);
    // A value the object lacks is appended only when it is not the default.
    spots(s)[1].values[0].value = f(2.5);
    const Json hut = scene::merge_state(doc, s)["plugins"]["lighting"]["entities"]["spot_light"][1];
    EXPECT_EQ(keys(hut), (std::vector<std::string>{"name", "position", "shadows", "intensity"}));
    EXPECT_EQ(hut["intensity"], 2.5);
}

TEST_F(SceneSaveEntitiesTest, RenameKeepsTheObjectAndItsUnderscoreKeys) {
    auto s = state();
    spots(s)[0].name = "cove";
    const Json beach = scene::merge_state(doc, s)["plugins"]["lighting"]["entities"]["spot_light"][0];
    Json expected = doc["plugins"]["lighting"]["entities"]["spot_light"][0];
    expected["name"] = "cove";
    EXPECT_EQ(beach, expected);
    EXPECT_EQ(keys(beach), (std::vector<std::string>{"name", "_why", "intensity", "position"}));
}

TEST_F(SceneSaveEntitiesTest, DeletedEntityIsDroppedAndTheRestKept) {
    auto s = state();
    spots(s).erase(spots(s).begin());
    const Json out = scene::merge_state(doc, s);
    const Json &list = out["plugins"]["lighting"]["entities"]["spot_light"];
    ASSERT_EQ(list.size(), 1u);
    EXPECT_EQ(list[0], doc["plugins"]["lighting"]["entities"]["spot_light"][1]);
    EXPECT_EQ(out["plugins"]["lighting"]["entities"]["_note"], "kept");
    spots(s).clear();
    EXPECT_EQ(scene::merge_state(doc, s)["plugins"]["lighting"]["entities"]["spot_light"], Json::array());
}

TEST_F(SceneSaveEntitiesTest, AddedEntityAppendedWithNameFirstAndOnlyNonDefaults) {
    auto s = state();
    spots(s).push_back(light("spot_light 2", "", 1, v3(0, 5, 0), false));
    const Json list = scene::merge_state(doc, s)["plugins"]["lighting"]["entities"]["spot_light"];
    ASSERT_EQ(list.size(), 3u);
    EXPECT_EQ(list[2].dump(), R"({"name":"spot_light 2","position":[0.0,5.0,0.0]})");
    // The order is the state's: a reordered list is written in that order.
    std::swap(spots(s)[0], spots(s)[2]);
    const Json moved = scene::merge_state(doc, s)["plugins"]["lighting"]["entities"]["spot_light"];
    EXPECT_EQ(moved[0]["name"], "spot_light 2");
    EXPECT_EQ(moved[2], doc["plugins"]["lighting"]["entities"]["spot_light"][0]);
}

TEST_F(SceneSaveEntitiesTest, NewEntityNamedLikeADeletedOneGetsAFreshObject) {
    auto s = state();
    spots(s)[0] = light("beach", "", 4, v3(-8, 14, 8), false); // deleted, then added again
    const Json beach = scene::merge_state(doc, s)["plugins"]["lighting"]["entities"]["spot_light"][0];
    EXPECT_FALSE(beach.contains("_why")) << beach.dump();
    EXPECT_EQ(keys(beach), (std::vector<std::string>{"name", "intensity", "position"}));
}

TEST_F(SceneSaveEntitiesTest, KindsAndPluginsAddedOnlyWithEntities) {
    auto s = state();
    s.plugins[0].kinds.push_back({"point_light", {}});
    EXPECT_EQ(scene::merge_state(doc, s), doc) << "an empty kind the file did not list is not added";
    s.plugins[0].kinds.back().entities.push_back(light("lagoon", "", 3, v3(7, 7, 6), false));
    const Json out = scene::merge_state(doc, s);
    EXPECT_EQ(keys(out["plugins"]["lighting"]["entities"]),
              (std::vector<std::string>{"_note", "spot_light", "point_light"}));

    scene::SceneState other;
    other.plugins.push_back({"primitives", true, {}, {{"box", {}}}});
    EXPECT_FALSE(scene::merge_state(doc, other)["plugins"].contains("primitives"));
    other.plugins[0].kinds[0].entities.push_back({"box0", "", {{&position, v3(1, 1, 1)}}});
    const Json added = scene::merge_state(doc, other)["plugins"]["primitives"];
    EXPECT_EQ(added.dump(), R"({"entities":{"box":[{"name":"box0","position":[1.0,1.0,1.0]}]}})");
}

TEST_F(SceneSaveEntitiesTest, MergedEntitiesStillParse) {
    auto s = state();
    spots(s)[0].name = "cove";
    spots(s).push_back(light("spot_light 2", "", 2, v3(0, 5, 0), true));
    const auto parsed = scene::parse_scene(scene::dump_scene(scene::merge_state(doc, s)), "merged.json");
    ASSERT_EQ(parsed.plugins.size(), 1u);
    const Json &list = parsed.plugins[0].entities["spot_light"];
    ASSERT_EQ(list.size(), 3u);
    EXPECT_EQ(list[0]["name"], "cove");
    EXPECT_EQ(list[2]["shadows"], true);
}

// The shipped multi-light scenes: one save writes them out byte for byte, and a second save of
// what the first wrote changes nothing.
TEST(SceneSaveRoundTripTest, LightingScenesSurviveSavesByteForByte) {
    for (const char *name : {"scenes/lighting.json", "scenes/lighting_spots.json"}) {
        SCOPED_TRACE(name);
        const std::string text = read_file(std::filesystem::path(ATOLL_SOURCE_DIR) / name);
        ASSERT_FALSE(text.empty());
        const Json document = scene::parse_scene(text, name).document;
        InferredKinds kinds;
        const auto state = kinds.state(document);
        ASSERT_FALSE(state.plugins.empty());
        const std::string once = scene::dump_scene(scene::merge_state(document, state));
        EXPECT_EQ(once, text);
        const Json reread = scene::parse_scene(once, name).document;
        EXPECT_EQ(scene::dump_scene(scene::merge_state(reread, kinds.state(reread))), once);
    }
}

// ---------------------------------------------------------------------------------------------
// Saves that keep the file's own text

namespace {

// The first number under "plugins", in the file's order, as a JSON pointer.
std::optional<Json::json_pointer> first_number(const Json &value, const Json::json_pointer &at) {
    if (value.is_number()) return at;
    if (value.is_object()) {
        for (const auto &[key, child] : value.items())
            if (auto found = first_number(child, at / key)) return found;
    } else if (value.is_array()) {
        for (size_t k = 0; k < value.size(); ++k)
            if (auto found = first_number(value[k], at / k)) return found;
    }
    return std::nullopt;
}

// The parts of `a` and `b` between their common prefix and common suffix.
std::pair<std::string, std::string> difference(const std::string &a, const std::string &b) {
    size_t head = 0, tail = 0;
    while (head < a.size() && head < b.size() && a[head] == b[head]) ++head;
    while (tail < a.size() - head && tail < b.size() - head && a[a.size() - 1 - tail] == b[b.size() - 1 - tail]) ++tail;
    return {a.substr(head, a.size() - head - tail), b.substr(head, b.size() - head - tail)};
}

} // namespace

// One value edited in every shipped scene: the saved text differs from the file in that
// value's text alone, whatever the file's layout (one-line objects, inline arrays, spacing).
TEST(SceneSaveTextTest, EveryShippedSceneChangesOnlyTheEditedValue) {
    size_t scenes = 0;
    for (const auto &entry : std::filesystem::directory_iterator(std::filesystem::path(ATOLL_SOURCE_DIR) / "scenes")) {
        if (entry.path().extension() != ".json") continue;
        SCOPED_TRACE(entry.path().string());
        ++scenes;
        const std::string text = read_file(entry.path());
        const Json original = Json::parse(text);
        EXPECT_EQ(scene::save_text(text, original, original), text) << "no edit, no change";
        const auto at = first_number(original["plugins"], Json::json_pointer("/plugins"));
        ASSERT_TRUE(at) << "a scene with a number under plugins";
        Json edited = original;
        edited[*at] = original[*at].get<double>() + 1.25;
        const std::string saved = scene::save_text(text, original, edited);
        EXPECT_EQ(Json::parse(saved), edited);
        const auto [was, now] = difference(text, saved);
        EXPECT_EQ(Json::parse(was), original[*at])
            << "only the value's text differs: '" << was << "' -> '" << now << "'";
        EXPECT_EQ(Json::parse(now), edited[*at]) << now;
    }
    EXPECT_GE(scenes, 10u);
}

TEST(SceneSaveTextTest, AddedAndRemovedMembersAreEditsBesideTheirNeighbours) {
    const std::string text = R"({
  "atoll_scene": 1,
  "plugins": {
    "lighting": {
      "params": {"pcf_radius": 1,   "_kept":  [1,2]},
      "entities": {
        "spot_light": [
          {"name": "beach", "_why": "over the sand", "intensity": 4.0, "position": [-8, 14, 8]},
          {"name": "hut", "position": [0, 9, -10], "shadows": true},
          {"name": "pier", "intensity": 2e1}
        ]
      }
    }
  }
}
)";
    const Json original = Json::parse(text);
    Json edited = original;
    auto &spots = edited["plugins"]["lighting"]["entities"]["spot_light"];
    spots.erase(1);                                                        // hut goes
    spots.push_back(Json::parse(R"({"name": "cove", "intensity": 3.5})")); // cove comes
    edited["plugins"]["lighting"]["params"]["shadow_map_size"] = "1024";
    edited["plugins"]["lighting"]["params"].erase("pcf_radius");
    const std::string saved = scene::save_text(text, original, edited);
    EXPECT_EQ(Json::parse(saved), edited);
    EXPECT_EQ(saved, R"({
  "atoll_scene": 1,
  "plugins": {
    "lighting": {
      "params": {"_kept":  [1,2], "shadow_map_size": "1024"},
      "entities": {
        "spot_light": [
          {"name": "beach", "_why": "over the sand", "intensity": 4.0, "position": [-8, 14, 8]},
          {"name": "pier", "intensity": 2e1},
          {"name": "cove", "intensity": 3.5}
        ]
      }
    }
  }
}
)");
}

TEST(SceneSaveTextTest, ATextThatIsNotTheDocumentsIsWrittenWhole) {
    const Json original = Json::parse(R"({"atoll_scene": 1, "plugins": {}})");
    Json edited = original;
    edited["plugins"]["sky"] = Json::object();
    EXPECT_EQ(scene::save_text("{\"other\": 2}", original, edited), scene::dump_scene(edited));
    EXPECT_EQ(Json::parse(scene::save_text(R"({"atoll_scene": 1, "plugins": {}})", original, edited)), edited);
}

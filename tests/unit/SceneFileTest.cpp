#include "scene/scene_file.hpp"
#include "scene_test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <unistd.h>

using namespace atl::scene;
using atl::test::error_of;
using atl::test::pos_of;

namespace {

const char *const kFullScene = R"({
  "atoll_scene": 1,
  "_comment": "kept as written",
  "output": {"width": 640, "height": 360, "resource": "tonemap.out"},
  "time": 2.5,
  "camera": {
    "position": [1, 2, 3],
    "target": [0, 0.5, 0],
    "up": [0, 1, 0],
    "fov_y_degrees": 45,
    "near": 0.5,
    "far": 500
  },
  "plugins": {
    "sky": {"params": {"top_color": [0.1, 0.2, 0.3], "exposure": 1.5}},
    "org.example.hello": {"enabled": false, "params": {"gain": 2, "_note": "x"}},
    "ground": {}
  }
})";

// A minimal valid scene with `extra` spliced in as further top-level members.
std::string scene_with(const std::string &extra) {
    return "{\n  \"atoll_scene\": 1,\n  \"plugins\": {}" + (extra.empty() ? "" : ",\n  " + extra) + "\n}\n";
}

std::vector<std::string> keys_of(const Json &object) {
    std::vector<std::string> keys;
    for (const auto &item : object.items()) keys.push_back(item.key());
    return keys;
}

} // namespace

TEST(SceneFileTest, FullSceneFields) {
    const Scene s = parse_scene(kFullScene, "scenes/full.json");
    EXPECT_EQ(s.path, "scenes/full.json");
    EXPECT_EQ(s.width, 640u);
    EXPECT_EQ(s.height, 360u);
    EXPECT_EQ(s.output, "tonemap.out");
    EXPECT_DOUBLE_EQ(s.time, 2.5);
    EXPECT_EQ(s.camera.position, (std::array<float, 3>{1, 2, 3}));
    EXPECT_EQ(s.camera.target, (std::array<float, 3>{0, 0.5f, 0}));
    EXPECT_EQ(s.camera.up, (std::array<float, 3>{0, 1, 0}));
    EXPECT_FLOAT_EQ(s.camera.fov_y_degrees, 45);
    EXPECT_FLOAT_EQ(s.camera.near_plane, 0.5f);
    EXPECT_FLOAT_EQ(s.camera.far_plane, 500);

    ASSERT_EQ(s.plugins.size(), 3u);
    EXPECT_EQ(s.plugins[0].name, "sky");
    EXPECT_TRUE(s.plugins[0].enabled);
    EXPECT_EQ(s.plugins[0].params.dump(), R"({"top_color":[0.1,0.2,0.3],"exposure":1.5})");
    EXPECT_EQ(s.plugins[1].name, "org.example.hello");
    EXPECT_FALSE(s.plugins[1].enabled);
    EXPECT_EQ(s.plugins[1].params.dump(), R"({"gain":2})"); // "_note" is not a parameter
    EXPECT_EQ(s.plugins[2].name, "ground");
    EXPECT_TRUE(s.plugins[2].enabled);
    EXPECT_TRUE(s.plugins[2].params.is_object());
    EXPECT_TRUE(s.plugins[2].params.empty());
}

TEST(SceneFileTest, DocumentKeepsKeyOrderAndEverything) {
    const Scene s = parse_scene(kFullScene, "x.json");
    EXPECT_EQ(keys_of(s.document),
              (std::vector<std::string>{"atoll_scene", "_comment", "output", "time", "camera", "plugins"}));
    EXPECT_EQ(keys_of(s.document["output"]), (std::vector<std::string>{"width", "height", "resource"}));
    EXPECT_EQ(keys_of(s.document["camera"]),
              (std::vector<std::string>{"position", "target", "up", "fov_y_degrees", "near", "far"}));
    EXPECT_EQ(keys_of(s.document["plugins"]), (std::vector<std::string>{"sky", "org.example.hello", "ground"}));
    EXPECT_EQ(s.document["_comment"], "kept as written");
    EXPECT_EQ(s.document["plugins"]["org.example.hello"]["params"]["_note"], "x");
    // The document is the file itself: reparsing its dump gives the same document.
    EXPECT_EQ(parse_scene(s.document.dump(2), "x.json").document, s.document);
    EXPECT_EQ(s.document, Json::parse(kFullScene));
}

TEST(SceneFileTest, DefaultsWhenOptionalKeysAreAbsent) {
    const Scene s = parse_scene(R"({"atoll_scene": 1, "plugins": {}})", "x.json");
    const Camera camera;
    EXPECT_EQ(s.width, 1280u);
    EXPECT_EQ(s.height, 720u);
    EXPECT_EQ(s.output, "") << "no output named: the host picks the post-processing chain's last stage";
    EXPECT_EQ(s.time, 0.0);
    EXPECT_EQ(s.camera.position, camera.position);
    EXPECT_EQ(s.camera.fov_y_degrees, camera.fov_y_degrees);
    EXPECT_TRUE(s.plugins.empty());
}

TEST(SceneFileTest, PositionsOfKeysAndValues) {
    const std::string text = kFullScene;
    const Scene s = parse_scene(text, "x.json");
    auto at = [&](const std::string &pointer) {
        const SourcePos p = s.positions.at(pointer);
        return std::to_string(p.line) + ":" + std::to_string(p.column);
    };
    auto key_at = [&](const std::string &pointer) {
        const SourcePos p = s.positions.key_at(pointer);
        return std::to_string(p.line) + ":" + std::to_string(p.column);
    };
    EXPECT_EQ(at(""), "1:1");
    EXPECT_EQ(key_at("/atoll_scene"), "2:3");
    EXPECT_EQ(at("/atoll_scene"), "2:18");
    EXPECT_EQ(key_at("/camera/fov_y_degrees"), "10:5");
    EXPECT_EQ(at("/camera/fov_y_degrees"), "10:22");
    EXPECT_EQ(at("/camera"), "6:13");
    EXPECT_EQ(at("/camera/target/1"), pos_of(text, "0.5, 0]"));
    EXPECT_EQ(at("/output/resource"), pos_of(text, "\"tonemap.out\""));
    EXPECT_EQ(at("/_comment"), pos_of(text, "\"kept as written\""));
    EXPECT_EQ(at("/plugins/sky/params/exposure"), pos_of(text, "1.5}"));
    EXPECT_EQ(key_at("/plugins/org.example.hello"), pos_of(text, "\"org.example.hello\""));
    EXPECT_EQ(at("/plugins/org.example.hello/enabled"), pos_of(text, "false"));
    EXPECT_EQ(at("/plugins/ground"), pos_of(text, "{}"));
    // Absent pointers fall back to their nearest known ancestor.
    EXPECT_EQ(at("/camera/nothing/here"), "6:13");
    EXPECT_EQ(key_at("/camera/nothing"), "6:13");
    EXPECT_EQ(s.where("/camera/fov_y_degrees"), "x.json:10:22");
    EXPECT_EQ(s.where_key("/camera/fov_y_degrees"), "x.json:10:5");
}

TEST(SceneFileTest, PositionsOfTrickyTokens) {
    // Escaped quotes and backslashes in strings, exponents, literals, and a two-byte UTF-8
    // character that counts as one column.
    const std::string text = "{\"atoll_scene\": 1, \"plugins\": {},\n"
                             " \"_a\\\"b\": [ -1.5e3 , true,null,\"q\\\\\"], \"_\xc3\xa9\": \"\xc3\xa9\", \"_k\": 30}";
    const Scene s = parse_scene(text, "x.json");
    auto at = [&](const std::string &pointer, bool key = false) {
        const SourcePos p = key ? s.positions.key_at(pointer) : s.positions.at(pointer);
        return std::to_string(p.line) + ":" + std::to_string(p.column);
    };
    EXPECT_EQ(at("/_a\"b", true), "2:2");
    EXPECT_EQ(at("/_a\"b"), "2:11");
    EXPECT_EQ(at("/_a\"b/0"), "2:13");
    EXPECT_EQ(at("/_a\"b/1"), "2:22");
    EXPECT_EQ(at("/_a\"b/2"), "2:27");
    EXPECT_EQ(at("/_a\"b/3"), "2:32");
    EXPECT_EQ(at("/_\xc3\xa9", true), "2:40");
    EXPECT_EQ(at("/_\xc3\xa9"), "2:46");
    EXPECT_EQ(at("/_k", true), "2:51");
    EXPECT_EQ(at("/_k"), "2:57");
    EXPECT_EQ(s.document["_a\"b"].dump(), R"([-1500.0,true,null,"q\\"])");
}

TEST(SceneFileTest, PointerEscape) {
    EXPECT_EQ(pointer_escape("sky"), "sky");
    EXPECT_EQ(pointer_escape("a/b~c"), "a~1b~0c");
    EXPECT_EQ(pointer_escape("~1"), "~01");
    const Scene s = parse_scene("{\"atoll_scene\": 1, \"plugins\": {\"sky\": {\"params\": {\"a/b\": 1}}}}", "x.json");
    EXPECT_EQ(s.where("/plugins/sky/params/a~1b"), "x.json:1:58");
}

TEST(SceneFileTest, WhereWithoutPositionsIsJustThePath) {
    Scene s;
    s.path = "generated";
    EXPECT_EQ(s.where("/camera"), "generated");
    EXPECT_EQ(s.positions.at("/camera").line, 0);
}

TEST(SceneFileTest, SyntaxErrorMissingComma) {
    const std::string text = "{\n  \"atoll_scene\": 1\n  \"plugins\": {}\n}\n";
    // nlohmann detects the error on the last character of the unexpected token.
    EXPECT_EQ(error_of(text),
              "x.json:3:11: invalid JSON: syntax error while parsing object - unexpected string literal; "
              "expected '}'");
}

TEST(SceneFileTest, SyntaxErrorsAtTheirPositions) {
    EXPECT_EQ(error_of(""), "x.json:1:1: invalid JSON: syntax error while parsing value - unexpected end of input; "
                            "expected '[', '{', or a literal");
    // End of input is reported just past the last character.
    EXPECT_EQ(error_of("{\"atoll_scene\": 1,\n \"plugins\": {}"),
              "x.json:2:15: invalid JSON: syntax error while parsing object - unexpected end of input; "
              "expected '}'");
    EXPECT_EQ(error_of("{\"atoll_scene\": 1,\n\n   \"plugins\": {},}"),
              "x.json:3:18: invalid JSON: syntax error while parsing object key - unexpected '}'; "
              "expected string literal");
    const std::string overflow = scene_with("\"time\": 1e400");
    const std::string error = error_of(overflow);
    EXPECT_EQ(error.substr(0, error.find(": ")), "x.json:4:15") << error;
    EXPECT_NE(error.find("invalid JSON: number overflow parsing '1e400'"), std::string::npos) << error;
}

TEST(SceneFileTest, DuplicateKeyIsAnError) {
    EXPECT_EQ(error_of("{\"atoll_scene\": 1,\n \"plugins\": {\"sky\": {},\n \"sky\": {}}}"),
              "x.json:3:2: duplicate key \"sky\" (first at line 2, column 14)");
}

TEST(SceneFileTest, TopLevelMustBeAnObject) {
    EXPECT_EQ(error_of("[1, 2]"), "x.json:1:1: a scene file must be a JSON object, got array [1,2]");
    EXPECT_EQ(error_of("  \"scene\""), "x.json:1:3: a scene file must be a JSON object, got string \"scene\"");
}

TEST(SceneFileTest, FormatVersion) {
    EXPECT_EQ(error_of("{\"plugins\": {}}"), "x.json:1:1: missing required key \"atoll_scene\" "
                                             "(the scene format version; this host reads "
                                             "version 1)");
    EXPECT_EQ(error_of("{\"atoll_scene\": 2, \"plugins\": {}}"),
              "x.json:1:17: scene format version 2 is not supported; this host reads version 1");
    EXPECT_EQ(error_of("{\"atoll_scene\": \"1\", \"plugins\": {}}"),
              "x.json:1:17: \"atoll_scene\" must be an integer format version, got string \"1\"");
    EXPECT_EQ(error_of("{\"atoll_scene\": 1.0, \"plugins\": {}}"),
              "x.json:1:17: \"atoll_scene\" must be an integer format version, got 1.0");
    // The version is checked before the keys, which a newer format may have added.
    EXPECT_EQ(error_of("{\"atoll_scene\": 3, \"lights\": [], \"plugins\": {}}"),
              "x.json:1:17: scene format version 3 is not supported; this host reads version 1");
}

TEST(SceneFileTest, MissingPlugins) {
    EXPECT_EQ(error_of("{\n  \"atoll_scene\": 1\n}"),
              "x.json:1:1: missing required key \"plugins\" (an object mapping plugin names to "
              "{\"enabled\": ..., \"params\": {...}}; may be empty)");
}

TEST(SceneFileTest, UnknownKeysListTheKnownOnes) {
    const std::string text = R"({
  "atoll_scene": 1,
  "output": {
    "width": 800,
    "colour": "red"
  },
  "plugins": {}
})";
    EXPECT_EQ(error_of(text), "x.json:5:5: unknown key \"colour\" in \"output\"; known keys: width, height, resource");
    EXPECT_EQ(error_of(scene_with("\"lights\": []")),
              "x.json:4:3: unknown key \"lights\" at the top level; known keys: atoll_scene, "
              "output, time, "
              "camera, plugins, presets");
    EXPECT_EQ(error_of(scene_with("\"camera\": {\"fov\": 50}")),
              "x.json:4:14: unknown key \"fov\" in \"camera\"; known keys: position, target, up, "
              "fov_y_degrees, near, far, path");
    EXPECT_EQ(error_of("{\"atoll_scene\": 1, \"plugins\": {\"sky\": {\"parameters\": {}}}}"),
              "x.json:1:40: unknown key \"parameters\" in plugin \"sky\"; known keys: enabled, params, entities");
}

TEST(SceneFileTest, UnderscoreKeysAreAllowedEverywhereAndKept) {
    const Scene s = parse_scene(R"({
  "_top": 1, "atoll_scene": 1,
  "output": {"_why": "thumbnail", "width": 64},
  "camera": {"_note": [1, 2], "fov_y_degrees": 30},
  "plugins": {
    "_disabled_for_now": {"whatever": true},
    "sky": {"_tuned_by": "me", "params": {"_old_exposure": 3, "exposure": 1}}
  }
})",
                                "x.json");
    EXPECT_EQ(s.width, 64u);
    EXPECT_FLOAT_EQ(s.camera.fov_y_degrees, 30);
    ASSERT_EQ(s.plugins.size(), 1u);
    EXPECT_EQ(s.plugins[0].name, "sky");
    EXPECT_EQ(s.plugins[0].params.dump(), R"({"exposure":1})");
    EXPECT_EQ(s.document["_top"], 1);
    EXPECT_EQ(s.document["output"]["_why"], "thumbnail");
    EXPECT_EQ(s.document["plugins"]["_disabled_for_now"]["whatever"], true);
    EXPECT_EQ(s.document["plugins"]["sky"]["params"]["_old_exposure"], 3);
}

TEST(SceneFileTest, WrongTypesNameExpectedAndActual) {
    const std::string width = "{\n  \"atoll_scene\": 1,\n"
                              "  \"output\": {\n"
                              "    \"width\": \"800\"\n"
                              "  },\n"
                              "  \"plugins\": {}\n}";
    EXPECT_EQ(error_of(width), "x.json:4:14: \"width\" must be an integer in [1, 16384], got string \"800\"");
    EXPECT_EQ(error_of(scene_with("\"output\": [640, 360]")),
              "x.json:4:13: \"output\" must be an object, got array [640,360]");
    EXPECT_EQ(error_of(scene_with("\"output\": {\"resource\": 5}")),
              "x.json:4:26: \"resource\" must be a non-empty resource name such as "
              "\"scene.color\", got 5");
    EXPECT_EQ(error_of(scene_with("\"time\": \"now\"")),
              "x.json:4:11: \"time\" must be a number of seconds, got string \"now\"");
    EXPECT_EQ(error_of(scene_with("\"camera\": true")), "x.json:4:13: \"camera\" must be an object, got boolean true");
    EXPECT_EQ(error_of(scene_with("\"camera\": {\"position\": [1, 2]}")),
              "x.json:4:26: \"position\" must be an array of 3 numbers [x, y, z], got array [1,2]");
    EXPECT_EQ(error_of(scene_with("\"camera\": {\"up\": [0, null, 0]}")),
              "x.json:4:24: \"up\" must be an array of 3 numbers [x, y, z], got null");
    EXPECT_EQ(error_of(scene_with("\"camera\": {\"target\": [0, 0, 1e39]}")),
              "x.json:4:31: \"target\" must be an array of 3 numbers [x, y, z] within single "
              "precision, got 1e+39");
    EXPECT_EQ(error_of("{\"atoll_scene\": 1, \"plugins\": []}"),
              "x.json:1:31: \"plugins\" must be an object, got array []");
    EXPECT_EQ(error_of("{\"atoll_scene\": 1, \"plugins\": {\"sky\": \"on\"}}"),
              "x.json:1:39: plugin \"sky\" must be an object, got string \"on\"");
    EXPECT_EQ(error_of("{\"atoll_scene\": 1, \"plugins\": {\"sky\": {\"enabled\": 1}}}"),
              "x.json:1:51: \"enabled\" must be true or false, got 1");
    EXPECT_EQ(error_of("{\"atoll_scene\": 1, \"plugins\": {\"sky\": {\"params\": [1]}}}"),
              "x.json:1:50: \"params\" of plugin \"sky\" must be an object, got array [1]");
    EXPECT_EQ(error_of("{\"atoll_scene\": 1, \"plugins\": {\"\": {}}}"),
              "x.json:1:32: a plugin name must not be empty");
}

TEST(SceneFileTest, OutputSizeBounds) {
    for (const char *bad : {"0", "-1", "16385", "1.5", "640.0", "1e10", "18446744073709551615"}) {
        const std::string text = scene_with(std::string("\"output\": {\"height\": ") + bad + "}");
        EXPECT_EQ(error_of(text), "x.json:" + pos_of(text, bad) +
                                      ": \"height\" must be an integer in [1, 16384], got " + Json::parse(bad).dump());
    }
    Scene s = parse_scene(scene_with("\"output\": {\"width\": 1, \"height\": 16384}"), "x.json");
    EXPECT_EQ(s.width, 1u);
    EXPECT_EQ(s.height, 16384u);
    s = parse_scene(scene_with("\"output\": {\"width\": 16384, \"height\": 1}"), "x.json");
    EXPECT_EQ(s.width, 16384u);
    EXPECT_EQ(s.height, 1u);
}

TEST(SceneFileTest, CameraChecks) {
    const std::string fov = "{\n  \"atoll_scene\": 1,\n"
                            "  \"camera\": {\n"
                            "    \"fov_y_degrees\": 200\n"
                            "  },\n"
                            "  \"plugins\": {}\n}";
    EXPECT_EQ(error_of(fov), "x.json:4:22: \"fov_y_degrees\" must be a number in (0, 180), got 200");
    for (const char *bad : {"0", "180", "-5", "179.99999999"}) {
        const std::string text = scene_with(std::string("\"camera\": {\"fov_y_degrees\": ") + bad + "}");
        EXPECT_EQ(error_of(text),
                  "x.json:" + pos_of(text, bad) + ": \"fov_y_degrees\" must be a number in (0, 180), got " + bad);
    }
    EXPECT_FLOAT_EQ(parse_scene(scene_with("\"camera\": {\"fov_y_degrees\": 179.5}"), "x.json").camera.fov_y_degrees,
                    179.5f);
    EXPECT_EQ(error_of(scene_with("\"camera\": {\"fov_y_degrees\": \"wide\"}")),
              "x.json:4:31: \"fov_y_degrees\" must be a number in (0, 180), got string \"wide\"");
    EXPECT_EQ(error_of(scene_with("\"camera\": {\"near\": 0}")), "x.json:4:22: \"near\" must be a number > 0, got 0");
    EXPECT_EQ(error_of(scene_with("\"camera\": {\"near\": -0.1}")),
              "x.json:4:22: \"near\" must be a number > 0, got -0.1");
    EXPECT_EQ(error_of(scene_with("\"camera\": {\"near\": 1, \"far\": 1}")),
              "x.json:4:32: \"far\" must be greater than \"near\" (1), got 1");
    EXPECT_EQ(error_of(scene_with("\"camera\": {\"far\": 0.05}")),
              "x.json:4:21: \"far\" must be greater than \"near\" (0.1), got 0.05");
    EXPECT_EQ(error_of(scene_with("\"camera\": {\"near\": 2000}")),
              "x.json:4:22: \"near\" must be less than \"far\" (1000 when not given), got 2000");
    EXPECT_EQ(error_of(scene_with("\"camera\": {\"position\": [1, 2, 3], \"target\": [1, 2, 3]}")),
              "x.json:4:47: \"target\" must differ from \"position\"");
    EXPECT_EQ(error_of(scene_with("\"camera\": {\"position\": [0, 5, 0], \"target\": [0, 0, 0]}")),
              "x.json:4:13: \"up\" must be non-zero and not parallel to the view direction (target "
              "- position)");
    EXPECT_EQ(error_of(scene_with("\"camera\": {\"up\": [0, 0, 0]}")),
              "x.json:4:20: \"up\" must be non-zero and not parallel to the view direction (target "
              "- position)");
    EXPECT_NO_THROW(parse_scene(
        scene_with("\"camera\": {\"position\": [0, 5, 0], \"target\": [0, 0, 0], \"up\": [0, 0, -1]}"), "x.json"));
}

TEST(SceneFileTest, PluginsKeepFileOrder) {
    const Scene s = parse_scene(R"({"atoll_scene": 1, "plugins": {"zeta": {}, "alpha": {"enabled": false},)"
                                R"( "org.example.hello": {}, "mid": {}}})",
                                "x.json");
    std::vector<std::string> names;
    for (const auto &p : s.plugins) names.push_back(p.name);
    EXPECT_EQ(names, (std::vector<std::string>{"zeta", "alpha", "org.example.hello", "mid"}));
    EXPECT_FALSE(s.plugins[1].enabled);
    EXPECT_TRUE(s.plugins[2].enabled);
}

TEST(SceneFileTest, PluginParamsAreKeptRaw) {
    const Scene s = parse_scene(R"({"atoll_scene": 1, "plugins": {"sky": {"params": {"mode": "aces", "samples": 1.5,)"
                                R"( "list": [1, {"a": null}]}}}})",
                                "x.json");
    EXPECT_EQ(s.plugins[0].params.dump(), R"({"mode":"aces","samples":1.5,"list":[1,{"a":null}]})");
    EXPECT_EQ(s.where("/plugins/sky/params/samples"), "x.json:1:78");
}

TEST(SceneFileTest, LoadSceneFile) {
    char path[] = "/tmp/atoll_scene_test_XXXXXX";
    const int fd = mkstemp(path);
    ASSERT_GE(fd, 0);
    close(fd);
    { std::ofstream(path) << "{\"atoll_scene\": 1,\n \"plugins\": {\"sky\": {}},\n \"time\": -1}"; }
    const Scene s = load_scene_file(path);
    EXPECT_EQ(s.path, path);
    ASSERT_EQ(s.plugins.size(), 1u);
    EXPECT_EQ(s.time, -1.0);
    { std::ofstream(path) << "{\"atoll_scene\": 1,\n \"plugins\": {\"sky\": 1}}"; }
    try {
        load_scene_file(path);
        ADD_FAILURE() << "accepted";
    } catch (const SceneError &e) {
        EXPECT_EQ(e.what(), std::string(path) + ":2:21: plugin \"sky\" must be an object, got 1");
    }
    std::remove(path);
}

TEST(SceneFileTest, UnreadableSceneFile) {
    try {
        load_scene_file("/nonexistent/atoll/scene.json");
        ADD_FAILURE() << "accepted";
    } catch (const SceneError &e) {
        EXPECT_STREQ(e.what(), "/nonexistent/atoll/scene.json: cannot read scene file: No such file or directory");
    }
    try {
        load_scene_file("/tmp");
        ADD_FAILURE() << "accepted";
    } catch (const SceneError &e) {
        EXPECT_STREQ(e.what(), "/tmp: cannot read scene file: Is a directory");
    }
}

// Scene files are bounded input: a hostile file is refused with the limit it crossed before it
// costs time or memory.

TEST(SceneFileTest, DeepNestingIsRefusedAtTheLimit) {
    // 50,000 brackets took 30 s and 5.5 GB to refuse while every value kept its full pointer.
    const std::string deep(50000, '[');
    EXPECT_EQ(error_of(deep), "x.json:1:65: nesting deeper than the limit of 64 arrays and objects inside one "
                              "another; a scene needs a few levels, so check for unbalanced brackets or flatten "
                              "the structure");
    // The same limit inside a scene, counted from the top-level object: 63 arrays under it
    // reach the limit, one more crosses it.
    const std::string inner = std::string(63, '[') + std::string(63, ']');
    const Scene s = parse_scene(scene_with("\"_deep\": " + inner), "x.json");
    std::string innermost = "/_deep";
    for (int i = 0; i < 62; ++i) innermost += "/0";
    EXPECT_EQ(s.positions.at(innermost).column, 12 + 62);
    const std::string crossed = "x.json:4:75: nesting deeper than the limit of 64";
    EXPECT_EQ(error_of(scene_with("\"_deep\": [" + inner + "]")).substr(0, crossed.size()), crossed);
}

TEST(SceneFileTest, AtTheDepthLimitTheSchemaSpeaks) {
    const std::string at_limit = std::string(64, '[') + std::string(64, ']');
    EXPECT_EQ(error_of(at_limit),
              "x.json:1:1: a scene file must be a JSON object, got array " + std::string(37, '[') + "...");
}

TEST(SceneFileTest, OverSizeTextIsRefused) {
    const std::string big(kMaxSceneBytes + 1, ' ');
    EXPECT_EQ(error_of(big), "x.json:1:1: scene file of 16777217 bytes is over the limit of 16 MiB; "
                             "a scene holds settings, so keep large data (heightmaps, meshes) in "
                             "the files it names");
}

TEST(SceneFileTest, OverSizeFileIsRefusedBeforeReading) {
    char path[] = "/tmp/atoll_scene_big_XXXXXX";
    const int fd = mkstemp(path);
    ASSERT_GE(fd, 0);
    // Sparse: reading it would take minutes and 64 GiB, so a quick refusal was made unread.
    ASSERT_EQ(ftruncate(fd, off_t(64) << 30), 0);
    close(fd);
    try {
        load_scene_file(path);
        ADD_FAILURE() << "accepted";
    } catch (const SceneError &e) {
        EXPECT_EQ(e.what(), std::string(path) + ":1:1: scene file of 68719476736 bytes is over the "
                                                "limit of 16 MiB; a scene holds settings, so keep "
                                                "large data (heightmaps, meshes) in the files it names");
    }
    std::remove(path);
}

TEST(SceneFileTest, LongKeysAndManyMembersParseInLinearTime) {
    // Both were quadratic: each element of an array under a 1 MB key copied the key into its
    // pointer (100 GB here), and each new member of an object searched all earlier ones.
    const std::string key = "_" + std::string(1 << 20, 'k');
    std::string elements = "0";
    for (int i = 1; i < 100000; ++i) elements += ",0";
    std::string members = "\"_m0\": 0";
    for (int i = 1; i < 100000; ++i) members += ", \"_m" + std::to_string(i) + "\": 0";
    const Scene s =
        parse_scene(scene_with("\"" + key + "\": [" + elements + "],\n  \"_many\": {" + members + "}"), "x.json");
    EXPECT_EQ(s.document[key].size(), 100000u);
    EXPECT_EQ(s.document["_many"].size(), 100000u);
    EXPECT_EQ(s.positions.at("/" + key + "/99999").column, int(key.size()) + 8 + 2 * 99999);
    const SourcePos last = s.positions.key_at("/_many/_m99999");
    EXPECT_EQ(last.line, 5);
    const std::string twice = scene_with("\"_many\": {" + members + ", \"_m5\": 1}");
    EXPECT_EQ(error_of(twice), "x.json:4:" + std::to_string(13 + members.size() + 2) +
                                   ": duplicate key \"_m5\" (first at line " +
                                   pos_of(twice, "\"_m5\"").replace(1, 1, ", column ") + ")");
}

TEST(SceneFileTest, RawBytesInSyntaxErrorsAreEscaped) {
    // A damaged file: an invalid UTF-8 byte and a terminal escape sequence where a value goes.
    const std::string error = error_of("{\"atoll_scene\": \xff\x1b[31m}");
    EXPECT_NE(error.find("\\xff"), std::string::npos) << error;
    for (const char c : error) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << "raw byte " << int(static_cast<unsigned char>(c));
    // The token quoted by the reason may be all of an unterminated string: it is cut short.
    const std::string unterminated = error_of("{\"atoll_scene\": \"" + std::string(100000, 'a'));
    EXPECT_LT(unterminated.size(), 300u) << unterminated.substr(0, 300);
    EXPECT_EQ(unterminated.substr(unterminated.size() - 3), "...");
}

TEST(SceneFileTest, PresetsAreNamedSetsOfValues) {
    const auto scene = atl::scene::parse_scene(R"({
  "atoll_scene": 1,
  "plugins": {},
  "presets": {"low": {"sky.resolution_scale": 0.25, "lighting.spot_light[beach].intensity": 2, "_note": 1},
              "ultra": {}}
})",
                                               "x.json");
    ASSERT_EQ(scene.presets.size(), 2u);
    EXPECT_EQ(scene.presets[0].name, "low");
    ASSERT_EQ(scene.presets[0].values.size(), 2u); // "_note" is a comment
    EXPECT_EQ(scene.presets[0].values[1].first, "lighting.spot_light[beach].intensity");
    EXPECT_EQ(scene.presets[1].name, "ultra");
    EXPECT_EQ(error_of(scene_with("\"presets\": {\"low\": {\"exposure\": 1}}")),
              "x.json:4:23: preset key \"exposure\" must name plugin.param or plugin.kind[entity].param");
    EXPECT_EQ(error_of(scene_with("\"presets\": {\"low\": 3}")),
              "x.json:4:22: preset \"low\" must be an object, got 3");
}

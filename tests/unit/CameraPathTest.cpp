// Camera paths: the pose at a time (scene/camera_path.hpp), the "path" of a scene file's camera
// with its errors at line and column, and a save that keeps it.
#include "scene/camera_path.hpp"
#include "scene/scene_file.hpp"
#include "scene/scene_save.hpp"
#include "scene_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace atl::scene;
using atl::test::error_of;
using atl::test::pos_of;

namespace {

using V = std::array<float, 3>;

CameraPath path_of(std::vector<CameraKey> keys, Interpolation interpolation, bool loop = false) {
    CameraPath p;
    p.keys = std::move(keys);
    p.interpolation = interpolation;
    p.loop = loop;
    return p;
}

// Keys at uneven times along x, the target fixed but for one key.
CameraPath three(Interpolation interpolation) {
    return path_of({{0.0, {0, 10, 0}, {0, 0, 0}}, {1.0, {4, 10, 0}, {0, 0, 0}}, {3.0, {8, 10, 0}, {0, 2, 0}}},
                   interpolation);
}

void expect_near(const V &actual, const V &expected, float tolerance = 1e-5f) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(actual[c], expected[c], tolerance) << "component " << c;
}

// A scene whose camera has `path` as its "path" value, one member a line.
std::string scene_with_path(const std::string &path, const std::string &camera_extra = "") {
    return "{\n  \"atoll_scene\": 1,\n  \"camera\": {" + camera_extra + "\n    \"path\": " + path +
           "\n  },\n  \"plugins\": {}\n}\n";
}

const std::string k_keys = R"({"keys": [
      {"time": 0, "position": [0, 10, 10], "target": [0, 0, 0]},
      {"time": 2, "position": [8, 10, 10], "target": [0, 0, 0]}]})";

} // namespace

TEST(CameraPathTest, KeysAreHitExactlyAndEndsHold) {
    for (auto interpolation : {Interpolation::catmull_rom, Interpolation::linear}) {
        const CameraPath p = three(interpolation);
        for (const auto &key : p.keys) {
            const Pose pose = sample(p, key.time);
            EXPECT_EQ(pose.position, key.position); // bit for bit: a still first key keeps its golden
            EXPECT_EQ(pose.target, key.target);
        }
        EXPECT_EQ(sample(p, -5.0).position, p.keys.front().position);
        EXPECT_EQ(sample(p, 100.0).position, p.keys.back().position);
        EXPECT_EQ(sample(p, 100.0).target, p.keys.back().target);
        EXPECT_EQ(sample(p, std::nan("")).position, p.keys.front().position);
    }
}

TEST(CameraPathTest, LinearBetweenKeys) {
    const CameraPath p = three(Interpolation::linear);
    expect_near(sample(p, 0.25).position, {1, 10, 0});
    expect_near(sample(p, 2.0).position, {6, 10, 0}); // halfway through the 2 s segment
    expect_near(sample(p, 2.0).target, {0, 1, 0});
}

// Hermite with tangents (p[i+1] - p[i-1]) / (t[i+1] - t[i-1]), end keys doubled; the values
// are worked by hand: tangents along x are 4, (8 - 0) / 3 and 2 units per second.
TEST(CameraPathTest, CatmullRomBetweenKeys) {
    const CameraPath p = three(Interpolation::catmull_rom);
    // Segment 0 (h = 1) at s = 0.5: h00 = h01 = 0.5, h10 = 0.125, h11 = -0.125.
    expect_near(sample(p, 0.5).position, {0.5f * 0 + 0.125f * 4 + 0.5f * 4 - 0.125f * (8.0f / 3), 10, 0});
    // Segment 1 (h = 2) at s = 0.5; the target's tangents along y are 0, (2 - 0) / 3 and 1.
    expect_near(sample(p, 2.0).position, {6 + 0.25f * (8.0f / 3) - 0.25f * 2, 10, 0});
    expect_near(sample(p, 2.0).target, {0, 1 + 0.25f * (2.0f / 3) - 0.25f * 1, 0});
    // A straight, evenly timed line is traversed at constant speed: Catmull-Rom reproduces it.
    const CameraPath line = path_of({{0, {0, 0, 0}, {0, 0, -1}},
                                     {1, {1, 0, 0}, {1, 0, -1}},
                                     {2, {2, 0, 0}, {2, 0, -1}},
                                     {3, {3, 0, 0}, {3, 0, -1}}},
                                    Interpolation::catmull_rom);
    expect_near(sample(line, 1.25).position, {1.25f, 0, 0});
    expect_near(sample(line, 1.75).target, {1.75f, 0, -1});
}

TEST(CameraPathTest, LoopWrapsAndIsSmoothAcrossTheSeam) {
    // A square around the origin, closed: the last key repeats the first.
    CameraPath p = path_of({{0, {10, 5, 0}, {0, 0, 0}},
                            {1, {0, 5, 10}, {0, 0, 0}},
                            {2, {-10, 5, 0}, {0, 0, 0}},
                            {3, {0, 5, -10}, {0, 0, 0}},
                            {4, {10, 5, 0}, {0, 0, 0}}},
                           Interpolation::catmull_rom, true);
    expect_near(sample(p, 4.5).position, sample(p, 0.5).position);
    expect_near(sample(p, -0.5).position, sample(p, 3.5).position);
    expect_near(sample(p, 41.25).position, sample(p, 1.25).position, 1e-4f);
    // The velocity just before and just after the seam agree (no kink where the loop closes).
    const double e = 1e-3;
    const V before = sample(p, 4 - e).position, after = sample(p, 4 + e).position, at = sample(p, 4).position;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(at[c] - before[c], after[c] - at[c], 1e-4) << c;
    // Without the loop the seam holds the last key.
    p.loop = false;
    EXPECT_EQ(sample(p, 4.5).position, p.keys.back().position);
}

TEST(CameraPathTest, SceneFileReadsThePath) {
    const Scene s = parse_scene(scene_with_path(R"({"interpolation": "linear", "loop": false, "keys": [
      {"time": 1, "position": [0, 10, 0], "target": [0, 0, -1]},
      {"time": 3, "position": [8, 10, 0], "target": [1, 0, 0]}]})"),
                                "x.json");
    ASSERT_EQ(s.camera.path.keys.size(), 2u);
    EXPECT_EQ(s.camera.path.interpolation, Interpolation::linear);
    EXPECT_FALSE(s.camera.path.loop);
    EXPECT_EQ(s.camera.path.keys[1].time, 3.0);
    EXPECT_EQ(s.camera.path.keys[1].target, (V{1, 0, 0}));
    // The still pose readers see is the first key.
    EXPECT_EQ(s.camera.position, (V{0, 10, 0}));
    EXPECT_EQ(s.camera.target, (V{0, 0, -1}));
    const Scene d = parse_scene(scene_with_path(k_keys), "x.json");
    EXPECT_EQ(d.camera.path.interpolation, Interpolation::catmull_rom); // the default
    EXPECT_TRUE(parse_scene("{\"atoll_scene\": 1, \"plugins\": {}}", "x.json").camera.path.empty());
}

TEST(CameraPathTest, MalformedPathsNameLineAndColumn) {
    struct Case {
        std::string path;
        std::string at;   // the text whose position the message must carry
        std::string says; // part of the message
        std::string camera_extra = "";
    };
    const std::vector<Case> cases = {
        {"[1, 2]", "[1, 2]", "\"path\" must be an object"},
        {R"({"loop": true})", R"({"loop")", "missing required key \"keys\""},
        {R"({"keys": [{"time": 0, "position": [0, 1, 0], "target": [0, 0, 1]}]})", "[{", "at least 2 keys"},
        {R"({"keys": 3})", "3}", "at least 2 keys"},
        {R"({"keys": [{"time": 0, "position": [0, 1, 0], "target": [0, 0, 1]}, 7]})", "7]",
         "key 1 of \"path\" must be an object"},
        {R"({"keys": [{"time": 0, "position": [0, 1, 0], "target": [0, 0, 1]}, {"time": 1, "position": [0, 1, 0]}]})",
         "{\"time\": 1", "key 1 of \"path\" lacks \"target\""},
        {R"({"keys": [{"time": 2, "position": [0, 1, 0], "target": [0, 0, 1]}, {"time": 1, "position": [0, 1, 0], "target": [0, 0, 1]}]})",
         "1, \"position\": [0, 1, 0], \"target\": [0, 0, 1]}]", "must be greater than the previous key's (2), got 1"},
        {R"({"keys": [{"time": 0, "position": [0, 1, 0], "target": [0, 0, 1]}, {"time": 0, "position": [0, 1, 0], "target": [0, 0, 1]}]})",
         "0, \"position\": [0, 1, 0], \"target\": [0, 0, 1]}]", "must be greater than the previous key's (0)"},
        {R"({"keys": [{"time": 0, "position": [0, 1], "target": [0, 0, 1]}, {"time": 1, "position": [0, 1, 0], "target": [0, 0, 1]}]})",
         "[0, 1],", "\"position\" must be an array of 3 numbers"},
        {R"({"keys": [{"time": "0", "position": [0, 1, 0], "target": [0, 0, 1]}, {"time": 1, "position": [0, 1, 0], "target": [0, 0, 1]}]})",
         "\"0\"", "\"time\" must be a number of seconds"},
        {R"({"keys": [{"time": 0, "position": [0, 1, 0], "target": [0, 1, 0]}, {"time": 1, "position": [0, 1, 0], "target": [0, 0, 1]}]})",
         "[0, 1, 0]}", "\"target\" of key 0 must differ from \"position\""},
        {R"({"keys": [{"time": 0, "position": [0, 1, 0], "target": [0, 0, 1], "fov": 3}, {"time": 1, "position": [0, 1, 0], "target": [0, 0, 1]}]})",
         "\"fov\"", "unknown key \"fov\" in key 0 of \"path\"; known keys: time, position, target"},
        {R"({"interpolation": "cubic", "keys": []})", "\"cubic\"", "\"catmull_rom\" or \"linear\""},
        {R"({"loop": 1, "keys": []})", "1,", "\"loop\" must be true or false"},
        {R"({"loop": true, "keys": [{"time": 0, "position": [0, 1, 0], "target": [0, 0, 1]}, {"time": 1, "position": [1, 1, 0], "target": [0, 0, 1]}]})",
         "{\"time\": 1", "the last key must repeat the first key's position and target"},
        {k_keys, "\"position\": [1", "\"position\" and \"path\" both set the camera's pose",
         "\n    \"position\": [1, 2, 3],"},
    };
    for (const auto &c : cases) {
        const std::string text = scene_with_path(c.path, c.camera_extra);
        const std::string message = error_of(text);
        // Positions are searched inside the camera, past the scene's own members.
        const std::string where = "x.json:" + pos_of(text, c.at, text.find("\"camera\"")) + ": ";
        EXPECT_EQ(message.rfind(where, 0), 0u) << c.path << "\nexpected at " << where << "\n" << message;
        EXPECT_NE(message.find(c.says), std::string::npos) << c.path << "\n" << message;
    }
}

// A save merges what the host changed into the file: a camera still on its path keeps the path
// as written; one taken off it (the viewer's camera moved) writes its pose and drops the path.
TEST(CameraPathTest, SaveKeepsThePathAndItLoadsBack) {
    const std::string text = scene_with_path(k_keys, "\n    \"_note\": \"mine\",\n    \"fov_y_degrees\": 40,");
    const Scene loaded = parse_scene(text, "x.json");
    SceneState state;
    state.camera = loaded.camera;
    state.camera->fov_y_degrees = 50;
    const Scene again = parse_scene(dump_scene(merge_state(loaded.document, state)), "saved.json");
    EXPECT_EQ(again.camera.path, loaded.camera.path);
    EXPECT_EQ(again.camera.fov_y_degrees, 50.0f);
    EXPECT_EQ(again.document["camera"]["_note"], "mine");

    state.camera->path = {};
    state.camera->position = {1, 2, 3};
    const Scene left = parse_scene(dump_scene(merge_state(loaded.document, state)), "saved.json");
    EXPECT_TRUE(left.camera.path.empty());
    EXPECT_EQ(left.camera.position, (V{1, 2, 3}));
    EXPECT_EQ(left.camera.target, (V{0, 0, 0})); // the first key's target, written since it left the path
}

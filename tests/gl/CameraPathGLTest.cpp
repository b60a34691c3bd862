// A camera path drives the camera of `atoll render --frames`: each frame is the image a still
// camera at the path's pose for that time gives, and a path the host ignored would be seen.
#include "gl_test_support.hpp"

#include "image/image.hpp"

#include <cstdio>
#include <fstream>
#include <unistd.h>

using namespace atl::test;

namespace {
std::filesystem::path temp_path(const std::string &name) {
    return std::filesystem::temp_directory_path() / ("atoll-camera-path-" + std::to_string(getpid()) + "-" + name);
}

// Sky, a lit box and a plane, so a moved camera changes most pixels.
std::string scene(const std::string &name, const std::string &camera) {
    const auto path = temp_path(name + ".json");
    std::ofstream(path) << R"({"atoll_scene": 1, "camera": )" << camera << R"(,
  "plugins": {"sky": {}, "primitives": {"entities": {"box": [{"name": "box0"}], "plane": [{"name": "ground"}]}}}})";
    return path.string();
}

std::string still(const std::string &name, const std::string &position) {
    return scene(name, R"({"position": )" + position + R"(, "target": [0, 0.5, 0]})");
}

atl::image::Image render(const std::string &scene_file, const std::string &extra = "") {
    const auto out = temp_path("still.png");
    const auto r = run_atoll("render " + scene_file + " -o " + out.string() + " --size 96x54 " + extra);
    EXPECT_EQ(r.status, 0) << r.output;
    auto image = atl::image::read_image(out.string());
    std::filesystem::remove(out);
    return image;
}

std::string frame_file(int k) {
    char name[32];
    std::snprintf(name, sizeof name, "f_%04d.png", k);
    return temp_path(name).string();
}
} // namespace

// Linear keys at 0 s and 2 s: frames at 0, 1 and 2 s are the first key, the midpoint (exact in
// binary) and the last key.
TEST(CameraPathGLTest, RenderFramesFollowThePath) {
    const std::string path_scene = scene("path", R"({"path": {"interpolation": "linear", "keys": [
      {"time": 0, "position": [0, 3, 8], "target": [0, 0.5, 0]},
      {"time": 2, "position": [6, 2, 4], "target": [0, 0.5, 0]}]}})");
    const auto r = run_atoll("render " + path_scene + " -o " + temp_path("f_%04d.png").string() +
                             " --size 96x54 --frames 3 --time-step 1");
    ASSERT_EQ(r.status, 0) << r.output;
    const char *const poses[] = {"[0, 3, 8]", "[3, 2.5, 6]", "[6, 2, 4]"};
    std::vector<atl::image::Image> frames;
    for (int k = 0; k < 3; ++k) {
        frames.push_back(atl::image::read_image(frame_file(k)));
        std::filesystem::remove(frame_file(k));
        const auto expected = render(still("still" + std::to_string(k), poses[k]), "--time " + std::to_string(k));
        const auto d = atl::image::compare_rgb(frames[k], expected);
        EXPECT_EQ(d.max, 0.0f) << "frame " << k << " against a still camera at " << poses[k];
    }
    // The camera moved: every frame differs from the others (a still camera renders identically).
    for (int a = 0; a < 3; ++a)
        for (int b = a + 1; b < 3; ++b)
            EXPECT_GT(atl::image::compare_rgb(frames[a], frames[b]).mean, 0.002) << a << " against " << b;

    // Mutation: were the path ignored, the camera would stay at the first key, and frame 1's
    // check above would fail.
    const auto ignored = render(still("ignored", poses[0]), "--time 1");
    EXPECT_GT(atl::image::compare_rgb(ignored, frames[1]).mean, 0.002);
}

// Catmull-Rom over three keys, between keys and past the end (held), through --time.
TEST(CameraPathGLTest, CatmullRomPoseAndHeldEnd) {
    const std::string path_scene = scene("cr", R"({"path": {"keys": [
      {"time": 0, "position": [0, 3, 8], "target": [0, 0.5, 0]},
      {"time": 1, "position": [4, 3, 4], "target": [0, 0.5, 0]},
      {"time": 3, "position": [8, 3, 0], "target": [0, 0.5, 0]}]}})");
    // At 2 s (segment 1, h = 2, s = 0.5) x = 6 + 0.25 * (8/3) - 0.25 * 2 = 6.1666..., z = 8 - x:
    // the tangents along x are 4, 8/3 and 2 per second (unit test CameraPathTest has the algebra).
    const double x = 6 + 0.25 * (8.0 / 3) - 0.25 * 2;
    char pose[96];
    std::snprintf(pose, sizeof pose, "[%.9g, 3, %.9g]", x, 8 - x);
    const auto between = render(path_scene, "--time 2");
    const auto expected = render(still("cr_still", pose), "--time 2");
    // The still camera's pose went through decimal text: allow a rounding's worth of pixels.
    EXPECT_LT(atl::image::compare_rgb(between, expected).mean, 1e-4) << pose;
    EXPECT_EQ(
        atl::image::compare_rgb(render(path_scene, "--time 9"), render(still("end", "[8, 3, 0]"), "--time 9")).max,
        0.0f);
}

// --hold-camera keeps the camera at the path's pose at --time while the scene time advances
// (a benchmark of the animation without the fly-through): every frame is the still camera at
// that pose, though the path moves the camera between them. Mutation: were the path applied
// with the option (the hold ignored), frames 1 and 2 would differ from the still image, as the
// frames rendered without the option do.
TEST(CameraPathGLTest, HoldCameraKeepsThePoseAtTheStartTime) {
    const std::string path_scene = scene("hold", R"({"path": {"interpolation": "linear", "keys": [
      {"time": 0, "position": [0, 3, 8], "target": [0, 0.5, 0]},
      {"time": 2, "position": [6, 2, 4], "target": [0, 0.5, 0]}]}})");
    const auto expected = render(still("hold_still", "[3, 2.5, 6]"), "--time 1");
    for (const bool hold : {true, false}) {
        const auto r = run_atoll("render " + path_scene + " -o " + temp_path("f_%04d.png").string() +
                                 " --size 96x54 --time 1 --frames 3 --time-step 0.5" + (hold ? " --hold-camera" : ""));
        ASSERT_EQ(r.status, 0) << r.output;
        for (int k = 0; k < 3; ++k) {
            const auto frame = atl::image::read_image(frame_file(k));
            std::filesystem::remove(frame_file(k));
            const float max = atl::image::compare_rgb(frame, expected).max;
            if (hold || k == 0) EXPECT_EQ(max, 0.0f) << "frame " << k << (hold ? " held" : "");
            else EXPECT_GT(max, 0.0f) << "frame " << k << ": the path moves the camera without --hold-camera";
        }
    }
    // bench says that it holds the camera.
    const auto r = run_atoll("bench " + path_scene + " --size 32x18 --frames 2 --time-step 0.5 --hold-camera --json");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("\"hold_camera\": true"), std::string::npos) << r.output;
}

// "scene:" paths resolve against the folder of the scene file that the plugin's own host
// applied, so two hosts in one process (a viewer and a background render, two tests) each read
// their own scene's files.
#include "gl_test_support.hpp"

#include "scene/scene_file.hpp"

#include <fstream>
#include <unistd.h>

using atl::host::Engine;
using namespace atl::test;
namespace fs = std::filesystem;

namespace {

// A scene folder holding scene.json (the files test plugin, reading scene:level.txt) and
// level.txt with `level`; removed afterwards.
class SceneFolder {
public:
    SceneFolder(const std::string &name, const std::string &level)
        : path_(fs::temp_directory_path() / ("atoll-scene-folder-" + std::to_string(getpid()) + "-" + name)) {
        fs::remove_all(path_);
        fs::create_directories(path_);
        std::ofstream(path_ / "scene.json") << R"({"atoll_scene": 1, "output": {"width": 4, "height": 2},
            "plugins": {"org.atoll.test.files": {"params": {"path": "scene:level.txt"}}}})";
        std::ofstream(path_ / "level.txt") << level;
    }
    ~SceneFolder() { fs::remove_all(path_); }
    std::string scene() const { return (path_ / "scene.json").string(); }

private:
    fs::path path_;
};

float red(Engine &host) {
    host.render_frame(0.0, 0);
    return host.read_resource("scene.color").pixels[0];
}

} // namespace

TEST(SceneFolderGLTest, EachHostResolvesSceneFilesAgainstItsOwnScenesFolder) {
    const SceneFolder a("a", "0.25"), b("b", "0.75");
    Engine first(isolated_options({test_plugin_dir()}));
    Engine second(isolated_options({test_plugin_dir()}));
    first.apply_scene(atl::scene::load_scene_file(a.scene()));
    second.apply_scene(atl::scene::load_scene_file(b.scene()));
    // The second host's scene, applied last, leaves the first host's folder as it was.
    EXPECT_FLOAT_EQ(red(first), 0.25f);
    EXPECT_FLOAT_EQ(red(second), 0.75f);
    first.apply_scene(atl::scene::load_scene_file(b.scene()));
    EXPECT_FLOAT_EQ(red(first), 0.75f);
    EXPECT_FLOAT_EQ(red(second), 0.75f);
}

TEST(SceneFolderGLTest, AHostWithoutASceneFileHasNoSceneFolder) {
    const SceneFolder a("c", "0.25");
    Engine first(isolated_options({test_plugin_dir()}));
    first.apply_scene(atl::scene::load_scene_file(a.scene()));
    Engine second(isolated_options({test_plugin_dir()}));
    second.load_plugins({"org.atoll.test.files"});
    second.settings().width = 4;
    second.settings().height = 2;
    LogCapture log;
    EXPECT_ANY_THROW(red(second));
    EXPECT_TRUE(log.contains("no scene file was applied")) << log.all();
    EXPECT_FLOAT_EQ(red(first), 0.25f);
}

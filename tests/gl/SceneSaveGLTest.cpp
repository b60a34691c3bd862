// Saving what a real host holds (host/scene_state.hpp, as the viewer does) into the scene it
// loaded: the shipped multi-light scene comes back byte for byte, and entity edits made through
// the host survive a save and a reload.
#include "gl_test_support.hpp"

#include "host/scene_state.hpp"

#include <fstream>
#include <sstream>

using namespace atl;

namespace {

std::string read_text(const std::filesystem::path &p) {
    std::stringstream s;
    s << std::ifstream(p).rdbuf();
    return s.str();
}

// What the viewer's Ctrl+S writes for `scene` loaded into a host.
struct Saved {
    std::unique_ptr<host::Engine> host;
    std::string text;
};
Saved load_and_save(const scene::Scene &scene, const std::function<void(host::Engine &)> &edit = {}) {
    Saved s{std::make_unique<host::Engine>(test::isolated_options({test::plugin_dir()})), {}};
    s.host->apply_scene(scene);
    if (edit) edit(*s.host);
    s.text = scene::dump_scene(scene::merge_state(scene.document, host::scene_state(*s.host, scene)));
    return s;
}

} // namespace

TEST(SceneSaveGLTest, LightingSpotsSavesByteForByteAndSaveLoadSaveIsStable) {
    const auto path = test::source_dir() / "scenes/lighting_spots.json";
    const std::string text = read_text(path);
    const std::string once = load_and_save(scene::parse_scene(text, path.string())).text;
    EXPECT_EQ(once, text);
    EXPECT_EQ(load_and_save(scene::parse_scene(once, "once.json")).text, once);
}

TEST(SceneSaveGLTest, EntityEditsThroughTheHostSurviveSaveAndLoad) {
    const auto path = test::source_dir() / "scenes/lighting_spots.json";
    const auto edited = load_and_save(scene::parse_scene(read_text(path), path.string()), [](host::Engine &h) {
        h.rename_entity("lighting", "spot_light", "tower", "beacon");
        h.remove_entity("lighting", "spot_light", "hut");
        h.add_entity("lighting", "spot_light", "dock");
        h.set_entity_parameter_json("lighting", "spot_light", "dock", "intensity", 7.5);
        h.set_entity_parameter_json("lighting", "spot_light", "pier", "outer_angle", 30);
    });
    const auto reread = scene::parse_scene(edited.text, "edited.json");
    const auto again = load_and_save(reread);
    EXPECT_EQ(again.text, edited.text);
    const auto &spots = again.host->entity_kind("lighting", "spot_light").entities();
    ASSERT_EQ(spots.size(), 3u);
    EXPECT_EQ(spots[0].name, "beacon");
    EXPECT_EQ(spots[1].name, "pier");
    EXPECT_EQ(spots[2].name, "dock");
    EXPECT_EQ(again.host->entity_parameter_json("lighting", "spot_light", "dock", "intensity"), 7.5);
    EXPECT_EQ(again.host->entity_parameter_json("lighting", "spot_light", "pier", "outer_angle"), 30.0);
    EXPECT_EQ(again.host->entity_parameter_json("lighting", "spot_light", "beacon", "shadow_far"), 60.0);
    // Nothing outside the edited lights moved.
    auto without_spots = [](scene::Json doc) {
        doc["plugins"]["lighting"]["entities"].erase("spot_light");
        return doc;
    };
    EXPECT_EQ(without_spots(reread.document), without_spots(scene::parse_scene(read_text(path), "x").document));
}

// The viewer saves the same open scene more than once: after a save, a renamed entity is found
// in the document under the name that save wrote.
TEST(SceneSaveGLTest, SecondSaveAfterARenameKeepsTheObject) {
    const auto path = test::source_dir() / "scenes/lighting_spots.json";
    scene::Json doc = scene::parse_scene(read_text(path), path.string()).document;
    doc["plugins"]["lighting"]["entities"]["spot_light"][0]["_why"] = "lights the tower";
    const auto scene = scene::parse_scene(scene::dump_scene(doc), path.string());
    host::Engine h(test::isolated_options({test::plugin_dir()}));
    h.apply_scene(scene);
    h.rename_entity("lighting", "spot_light", "tower", "beacon");
    const scene::Json first = scene::merge_state(scene.document, host::scene_state(h, scene));
    host::entities_saved(h); // what the viewer does after writing the file
    const scene::Json second = scene::merge_state(first, host::scene_state(h, scene));
    EXPECT_EQ(second["plugins"]["lighting"]["entities"]["spot_light"][0]["_why"], "lights the tower");
    EXPECT_EQ(second, first);
}

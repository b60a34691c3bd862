// Entities end to end through the raw C suites (tests/plugins/entity_plugin.c, a "dot" kind of
// at most 3 with a colour and a weight): what the plugin reads, stable ids, generations, and the
// scene file's errors.
#include "gl_test_support.hpp"

#include "scene/scene_file.hpp"

#include <functional>
#include <set>

using atl::host::Engine;
using namespace atl::test;

namespace {

constexpr const char *k_plugin = "org.atoll.test.dots";

std::string scene_with(const std::string &dots) {
    return R"({"atoll_scene": 1, "output": {"width": 4, "height": 2},
 "plugins": {"org.atoll.test.dots": {"entities": {"dot": )" +
           dots + "}}}}";
}

class EntitiesGLTest : public ::testing::Test {
protected:
    EntitiesGLTest() : host(isolated_options({test_plugin_dir()})) {}

    void apply(const std::string &text) { host.apply_scene(atl::scene::parse_scene(text, "dots.json")); }
    const atl::params::EntityKind &kind() const { return host.entity_kind(k_plugin, "dot"); }
    uint64_t id(const std::string &name) const { return kind().find(name).id; }
    uint64_t generation() const { return kind().generation(); }

    // Renders a frame; the plugin's report of what it read, or "" when it read nothing new.
    std::string render() {
        const size_t before = log.lines().size();
        host.render_frame(0.0, 0);
        std::string report;
        for (size_t k = before; k < log.lines().size(); ++k) {
            const auto at = log.lines()[k].find("dots: generation");
            if (at != std::string::npos) report += log.lines()[k].substr(at);
        }
        return report;
    }
    std::array<float, 3> first_pixel() const {
        const auto image = host.read_resource("scene.color");
        return {image.pixels[0], image.pixels[1], image.pixels[2]};
    }
    // The report the plugin logs when it reads the kind at generation `g`.
    std::string expected(uint64_t g, const std::vector<std::pair<std::string, std::string>> &dots) const {
        std::string s = "dots: generation " + std::to_string(g) + ", " + std::to_string(dots.size()) + ":";
        for (const auto &[name, values] : dots)
            s += " #" + std::to_string(id(name)) + " '" + name + "' " + values + ";";
        return s;
    }
    // The message of the SceneError that applying `text` throws.
    std::string scene_error(const std::string &text) {
        try {
            apply(text);
        } catch (const atl::scene::SceneError &e) {
            return e.what();
        }
        ADD_FAILURE() << "the scene was accepted:\n" << text;
        return "";
    }

    LogCapture log;
    Engine host;
};

} // namespace

TEST_F(EntitiesGLTest, CountInfoAndValuesReachThePlugin) {
    apply(scene_with(R"([{"name": "a", "color": [1, 0, 0], "weight": 2}, {"name": "b", "color": [0, 1, 0]}])"));
    EXPECT_EQ(render(), expected(generation(), {{"a", "1,0,0 2"}, {"b", "0,1,0 1"}})) << log.all();
    EXPECT_EQ(first_pixel(), (std::array<float, 3>{1, 0, 0}));
    EXPECT_NE(id("a"), id("b"));
    // --set and --add reach the plugin at its next frame, the new dot at its defaults.
    host.apply_assignment("org.atoll.test.dots.dot[a].color=0,0,1");
    host.apply_entity_command("org.atoll.test.dots.dot[c]", true);
    EXPECT_EQ(render(), expected(generation(), {{"a", "0,0,1 2"}, {"b", "0,1,0 1"}, {"c", "0.5,0.5,0.5 1"}}));
    EXPECT_EQ(first_pixel(), (std::array<float, 3>{0, 0, 1}));
}

TEST_F(EntitiesGLTest, NoEntitiesIsAScene) {
    apply(scene_with("[]"));
    EXPECT_EQ(render(), expected(generation(), {}));
    EXPECT_EQ(first_pixel(), (std::array<float, 3>{0, 0, 0}));
    // A scene that names the plugin without "entities" empties its kinds too.
    host.add_entity(k_plugin, "dot", "a");
    apply(R"({"atoll_scene": 1, "output": {"width": 4, "height": 2}, "plugins": {"org.atoll.test.dots": {}}})");
    EXPECT_TRUE(kind().entities().empty());
    EXPECT_EQ(render(), expected(generation(), {}));
}

TEST_F(EntitiesGLTest, IdsSurviveRenameReorderAndReapply) {
    apply(scene_with(R"([{"name": "a", "color": [1, 0, 0]}, {"name": "b", "color": [0, 1, 0]}])"));
    const uint64_t a = id("a"), b = id("b");
    host.rename_entity(k_plugin, "dot", "a", "alpha");
    EXPECT_EQ(id("alpha"), a);
    EXPECT_EQ(render(), expected(generation(), {{"alpha", "1,0,0 1"}, {"b", "0,1,0 1"}}));
    // Reordered (as the viewer's drag and a re-applied scene do): ids follow the names.
    host.set_entities_json(k_plugin, nlohmann::ordered_json::parse(R"({"dot": [{"name": "b"}, {"name": "alpha"}]})"));
    EXPECT_EQ(id("b"), b);
    EXPECT_EQ(id("alpha"), a);
    EXPECT_EQ(render(), expected(generation(), {{"b", "0.5,0.5,0.5 1"}, {"alpha", "0.5,0.5,0.5 1"}}));
    // A removed entity's id is never handed out again, not even to one of the same name.
    host.remove_entity(k_plugin, "dot", "alpha");
    host.add_entity(k_plugin, "dot", "alpha");
    EXPECT_NE(id("alpha"), a);
    EXPECT_NE(id("alpha"), b);
}

TEST_F(EntitiesGLTest, GenerationMovesOnEveryChangeAndNeverReturns) {
    apply(scene_with(R"([{"name": "a"}])"));
    std::set<uint64_t> seen{generation()};
    EXPECT_NE(render(), "");
    EXPECT_EQ(render(), "") << "nothing changed, yet the plugin saw a new generation";
    const std::vector<std::pair<std::string, std::function<void()>>> changes = {
        {"add", [&] { host.add_entity(k_plugin, "dot", "b"); }},
        {"--set", [&] { host.apply_assignment("org.atoll.test.dots.dot[b].weight=3"); }},
        {"edit", [&] { host.set_entity_parameter_json(k_plugin, "dot", "a", "weight", 4); }},
        {"rename", [&] { host.rename_entity(k_plugin, "dot", "b", "c"); }},
        {"duplicate", [&] { host.duplicate_entity(k_plugin, "dot", "c", "d"); }},
        {"remove", [&] { host.remove_entity(k_plugin, "dot", "d"); }},
        {"--remove", [&] { host.apply_entity_command("org.atoll.test.dots.dot[c]", false); }},
        {"--add", [&] { host.apply_entity_command("org.atoll.test.dots.dot[c]", true); }},
        {"reorder",
         [&] {
             host.set_entities_json(k_plugin,
                                    nlohmann::ordered_json::parse(R"({"dot": [{"name": "c"}, {"name": "a"}]})"));
         }},
        {"same scene again", [&] { apply(scene_with(R"([{"name": "a"}])")); }},
    };
    for (const auto &[what, change] : changes) {
        change();
        EXPECT_TRUE(seen.insert(generation()).second) << what << " left the generation at an old value";
        const std::string report = render();
        EXPECT_EQ(report.rfind("dots: generation " + std::to_string(generation()) + ",", 0), 0u)
            << what << ": the plugin did not see the new generation: " << report;
        EXPECT_EQ(render(), "") << what;
    }
    // A refused change changes nothing.
    const uint64_t before = generation();
    EXPECT_THROW(host.add_entity(k_plugin, "dot", "a"), atl::params::ParamError);
    EXPECT_THROW(host.rename_entity(k_plugin, "dot", "a", "x]"), atl::params::ParamError);
    EXPECT_THROW(apply(scene_with(R"([{"name": "a", "weight": 11}])")), atl::scene::SceneError);
    EXPECT_EQ(generation(), before);
    EXPECT_EQ(render(), "");
}

// Each mistake is an error at the file position of the offending value that names what is
// wrong and what exists, and leaves the entities as they were.
TEST_F(EntitiesGLTest, SceneFileErrorsNameThePlaceAndWhatExists) {
    apply(scene_with(R"([{"name": "kept"}])"));
    // Line 2 is ` "plugins": {"org.atoll.test.dots": {"entities": {"dot": ` and then the list, from
    // column 58; each position below is the first character of the offending value.
    const std::string names = "; names are 1 to 64 bytes of UTF-8 without control characters, '[', ']' or '='";
    const std::vector<std::pair<std::string, std::string>> cases = {
        {R"([{"name": "a"}, {"name": "b"}, {"name": "c"}, {"name": "d"}])",
         "dots.json:2:113: test.dots.dot: cannot add 'd': the kind holds at most 3 entities"},
        {R"([{"name": "a"}, {"name": "a"}])",
         "dots.json:2:83: test.dots.dot: an entity named 'a' already exists; names are unique within a kind"},
        {R"([{"name": ""}])", "dots.json:2:68: test.dots.dot: entity name \"\" is empty" + names},
        {R"([{"name": "a[1]"}])", "dots.json:2:68: test.dots.dot: entity name \"a[1]\" contains '['" + names},
        {R"([{"name": "a]"}])", "dots.json:2:68: test.dots.dot: entity name \"a]\" contains ']'" + names},
        {R"([{"name": "a=b"}])", "dots.json:2:68: test.dots.dot: entity name \"a=b\" contains '='" + names},
        {R"([{"name": "a\tb"}])",
         "dots.json:2:68: test.dots.dot: entity name \"a\\tb\" contains a control character" + names},
        {"[{\"name\": \"" + std::string(65, 'x') + "\"}]",
         "dots.json:2:68: test.dots.dot: entity name \"" + std::string(65, 'x') + "\" is longer than 64 bytes" + names},
        {R"([{"name": "a", "size": 1}])",
         "dots.json:2:81: 'test.dots.dot' has no parameter 'size'; its parameters: color (color), weight (float)"},
        {R"([{"name": "a", "weight": 11}])", "dots.json:2:83: test.dots.dot.weight: 11 is outside the range [0, 10]"},
        {R"([{"color": [1, 0, 0]}])",
         "dots.json:2:59: entity 0 of \"dot\" needs a \"name\" string, unique within its kind"},
        {R"({"name": "a"})", "dots.json:2:58: entity kind \"dot\" must list its entities"},
    };
    for (const auto &[dots, message] : cases) {
        const std::string error = scene_error(scene_with(dots));
        EXPECT_EQ(error.substr(0, message.size()), message) << dots;
        ASSERT_EQ(kind().entities().size(), 1u) << dots << ": a refused scene changed the entities";
        EXPECT_EQ(kind().entities()[0].name, "kept");
    }
    // An unknown kind names the kinds there are.
    std::string lamp = scene_with("[]");
    lamp.replace(lamp.find("\"dot\""), 5, "\"lamp\"");
    EXPECT_EQ(scene_error(lamp), "dots.json:2:59: plugin 'test.dots' has no entity kind 'lamp'; its kinds: dot");
    // Bytes that are not UTF-8 never reach the host as a name: the file is not JSON.
    const std::string bad = "dots.json:2:70: invalid JSON: syntax error while parsing value - invalid string: "
                            "ill-formed UTF-8 byte";
    EXPECT_EQ(scene_error(scene_with("[{\"name\": \"a\xff\"}]")).substr(0, bad.size()), bad);
}

// Names from the host's API meet the same rule as a scene file's; bytes that are not UTF-8 reach
// it only this way.
TEST_F(EntitiesGLTest, ApiNamesFollowTheSceneFilesRule) {
    apply(scene_with(R"([{"name": "kept"}])"));
    const std::string names = "; names are 1 to 64 bytes of UTF-8 without control characters, '[', ']' or '='";
    auto add_error = [&](const std::string &name) {
        try {
            host.add_entity(k_plugin, "dot", name);
        } catch (const atl::params::ParamError &e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    EXPECT_EQ(add_error("a\xff"), "test.dots.dot: entity name \"a\\ufffd\" is not valid UTF-8" + names);
    EXPECT_EQ(add_error("a=b"), "test.dots.dot: entity name \"a=b\" contains '='" + names);
    EXPECT_THROW(host.rename_entity(k_plugin, "dot", "kept", "a]"), atl::params::ParamError);
    EXPECT_EQ(add_error(std::string(64, 'x')), "accepted");
    ASSERT_EQ(kind().entities().size(), 2u);
    EXPECT_EQ(kind().entities()[0].name, "kept");
}

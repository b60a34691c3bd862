// Plugin ids are names, never paths: the grammar of plugin.h, applied wherever an id comes from
// outside (scene files, --set/--add prefixes, library file names), and the folder check of
// find_library. No GL: nothing here opens a library.
#include "params/parameter.hpp"
#include "plugin/plugin_library.hpp"
#include "scene/scene_file.hpp"
#include "util/printable.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace atl::plugin;

namespace {

// The message id_violation gives, or "" when the name is a valid id.
std::string violation(std::string_view name) { return id_violation(name); }

fs::path fresh_dir(const std::string &name) {
    const fs::path dir = fs::temp_directory_path() / ("atoll-id-" + std::to_string(getpid()) + "-" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

void touch(const fs::path &file) { std::ofstream(file) << "not a library"; }

} // namespace

TEST(PluginIdTest, AcceptsReverseDnsNamesAndShortNames) {
    for (const char *id :
         {"sky", "org.atoll.sky", "com.example.hello", "org.atoll.test.info_no_optional", "a-b.c_d", "0ad.x9", "x"})
        EXPECT_EQ(violation(id), "") << id;
    // Exactly at the limits: a 63-byte label, a 128-byte id.
    const std::string label(63, 'a');
    EXPECT_EQ(violation(label + ".b"), "");
    const std::string longest = std::string(63, 'a') + "." + std::string(62, 'b') + ".c";
    ASSERT_EQ(longest.size(), 128u);
    EXPECT_EQ(violation(longest), "");
    EXPECT_NE(violation(longest + "c").find("at most 128 bytes"), std::string::npos);
}

TEST(PluginIdTest, RefusesEveryFormOfPathWithItsRule) {
    struct Case {
        std::string name, rule;
    };
    const std::string bytes = "only [a-z0-9_-] and '.'";
    const std::string empty_label = "no empty label";
    const Case cases[] = {
        {"../../../../../../../../../../home/user/Downloads/evil", empty_label},
        {"/tmp/evil", bytes},           // absolute: '/' is not an id byte
        {"org.atoll./tmp/evil", bytes}, // a '/' after the org.atoll. prefix
        {"sky/../../evil", bytes},
        {"..", empty_label},
        {".", empty_label},
        {"sky.", empty_label},
        {".sky", empty_label},
        {"org..atoll", empty_label},
        {"a\\b", bytes},                      // backslash
        {std::string("sky\0evil", 8), bytes}, // NUL inside the text
        {"sky\x1b[31m", bytes},               // control byte (an escape sequence)
        {"sky\n", bytes},
        {"sky evil", bytes},
        {"SKY", bytes},        // upper case: file systems that fold case would alias ids
        {"\xd1\x95ky", bytes}, // Cyrillic dze, a look-alike of 's'
        {"sk\xc3\xbd", bytes}, // non-ASCII letter
        {"-sky", "begins with [a-z0-9]"},
        {"org.atoll._x", "begins with [a-z0-9]"},
        {std::string(64, 'a') + ".b", "at most 63 bytes"},
        {std::string(129, 'a'), "at most 128 bytes"},
        {"", "must not be empty"},
    };
    for (const auto &c : cases) {
        const std::string message = violation(c.name);
        EXPECT_NE(message.find("is not a plugin id"), std::string::npos) << atl::util::printable(c.name);
        EXPECT_NE(message.find(c.rule), std::string::npos) << atl::util::printable(c.name) << ": " << message;
        // The bytes are quoted printable: no raw control byte or NUL reaches a terminal.
        for (char ch : message) EXPECT_TRUE(ch >= 0x20 && ch < 0x7f) << message;
        EXPECT_THROW(resolve_id(c.name), LoadError);
    }
}

TEST(PluginIdTest, MessageNamesTheOffendingByte) {
    EXPECT_NE(violation("org.atoll./tmp/evil").find("(byte 11: '/')"), std::string::npos)
        << violation("org.atoll./tmp/evil");
    EXPECT_NE(violation("a\x01z").find("(byte 2: '\\x01')"), std::string::npos) << violation("a\x01z");
    size_t offset = 99;
    EXPECT_NE(atoll_plugin_id_error("ab/c", 4, &offset), nullptr);
    EXPECT_EQ(offset, 2u);
    EXPECT_EQ(atoll_plugin_id_error("ab.c", 4, &offset), nullptr);
}

TEST(PluginIdTest, ShortNameIsOneLabel) {
    EXPECT_EQ(violation(std::string(63, 'a')), "");
    EXPECT_EQ(resolve_id(std::string(63, 'a')), "org.atoll." + std::string(63, 'a'));
    EXPECT_NE(violation(std::string(64, 'a')).find("at most 63 bytes"), std::string::npos);
}

TEST(PluginIdTest, ResolveThrowsInvalidIdBeforeAnyLookup) {
    try {
        resolve_id("../evil");
        FAIL() << "resolve_id accepted a path";
    } catch (const LoadError &e) {
        EXPECT_EQ(e.kind(), LoadErrorKind::invalid_id);
    }
    try {
        find_library("/tmp/evil", {"/nonexistent-folder"});
        FAIL() << "find_library accepted a path";
    } catch (const LoadError &e) {
        EXPECT_EQ(e.kind(), LoadErrorKind::invalid_id) << e.what();
    }
}

TEST(PluginIdTest, AssignmentsAndEntityReferencesCheckThePluginPrefix) {
    using atl::params::ParamError;
    for (const char *text :
         {"../../evil.param=1", "/tmp/evil.param=1", "org.atoll./tmp/evil.x=1", "../x.kind[a].param=1"}) {
        try {
            atl::params::parse_assignment(text);
            FAIL() << text << " was accepted";
        } catch (const ParamError &e) {
            EXPECT_NE(std::string(e.what()).find("is not a plugin id"), std::string::npos) << e.what();
        }
    }
    EXPECT_THROW(atl::params::parse_entity_reference("../lighting.spot_light[a]"), ParamError);
    EXPECT_NO_THROW(atl::params::parse_assignment("org.example.foo.param=1"));
    EXPECT_NO_THROW(atl::params::parse_entity_reference("lighting.spot_light[a]"));
}

TEST(PluginIdTest, SceneFileRefusesAPathIdAtItsLineAndColumn) {
    const std::string text = "{\n  \"atoll_scene\": 1,\n  \"plugins\": {\n    \"sky\": {},\n"
                             "    \"../../../../home/user/Downloads/evil\": {}\n  }\n}\n";
    try {
        atl::scene::parse_scene(text, "downloaded.json");
        FAIL() << "the scene was accepted";
    } catch (const atl::scene::SceneError &e) {
        const std::string message = e.what();
        EXPECT_EQ(message.rfind("downloaded.json:5:5: ", 0), 0u) << message;
        EXPECT_NE(message.find("is not a plugin id"), std::string::npos) << message;
    }
    // A NUL and a look-alike written as JSON escapes reach the grammar as the bytes they are.
    for (const char *name : {"sky\\u0000evil", "\\u0455ky", "a\\\\b"}) {
        const std::string scene = std::string("{\"atoll_scene\": 1, \"plugins\": {\"") + name + "\": {}}}";
        EXPECT_THROW(atl::scene::parse_scene(scene, "s.json"), atl::scene::SceneError) << name;
    }
}

TEST(PluginIdTest, FoundFileMustResolveInsideItsFolder) {
    const fs::path outside = fresh_dir("outside"), plugins = fresh_dir("plugins");
    touch(outside / "org.atoll.evil.so");
    fs::create_symlink(outside / "org.atoll.evil.so", plugins / "org.atoll.evil.so");
    try {
        find_library("org.atoll.evil", {plugins});
        FAIL() << "a symlink leading out of the folder was accepted";
    } catch (const LoadError &e) {
        EXPECT_EQ(e.kind(), LoadErrorKind::outside_folder) << e.what();
        EXPECT_NE(std::string(e.what()).find("outside its folder"), std::string::npos) << e.what();
    }
    // A symlink that stays inside the folder (a versioned file) is the folder owner's layout.
    fs::create_directories(plugins / "versions");
    touch(plugins / "versions" / "org.atoll.good-1.2.so");
    fs::create_symlink("versions/org.atoll.good-1.2.so", plugins / "org.atoll.good.so");
    EXPECT_EQ(find_library("org.atoll.good", {plugins}), plugins / "org.atoll.good.so");
    fs::remove_all(outside);
    fs::remove_all(plugins);
}

TEST(PluginIdTest, ListingLeavesOutFilesNoIdCouldLoad) {
    const fs::path outside = fresh_dir("list-outside"), plugins = fresh_dir("list");
    touch(plugins / "org.atoll.fine.so");
    touch(plugins / "Not An Id.so");
    touch(outside / "org.atoll.away.so");
    fs::create_symlink(outside / "org.atoll.away.so", plugins / "org.atoll.away.so");
    const auto listed = list_libraries({plugins});
    ASSERT_EQ(listed.size(), 1u);
    EXPECT_EQ(listed[0].filename(), "org.atoll.fine.so");
    fs::remove_all(outside);
    fs::remove_all(plugins);
}

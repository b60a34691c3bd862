// A scene file, an option or a plugin's depends list cannot make the host run a library of its
// choosing. The library in build/untrusted/ writes a marker file from its constructor; every
// way of naming it is refused by rule and the marker never appears. The control test shows the
// marker does appear when the library is loaded, so its absence means something.
#include "gl_test_support.hpp"

#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <vector>

using namespace atl::test;
namespace fs = std::filesystem;

namespace {

struct Sandbox {
    fs::path dir = fs::temp_directory_path() / ("atoll-untrusted-" + std::to_string(getpid()));
    fs::path marker = dir / "constructor-ran";
    Sandbox() {
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    ~Sandbox() { fs::remove_all(dir); }

    std::string scene(const std::string &plugins_json) const {
        const fs::path path = dir / "downloaded.json";
        std::ofstream(path) << "{\n  \"atoll_scene\": 1,\n  \"plugins\": {\n    " << plugins_json << "\n  }\n}\n";
        return path.string();
    }
    Run atoll(const std::string &args) const { return run_atoll(args, "ATOLL_TEST_MARKER=" + marker.string()); }
    std::string out() const { return (dir / "out.png").string(); }
};

fs::path untrusted() { return binary_dir() / "untrusted"; }

std::string json_string(const std::string &text) {
    std::string out = "\"";
    for (char c : text) out += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
    return out + "\"";
}

} // namespace

TEST(UntrustedIdGLTest, MarkerLibraryRunsWhenLoaded) {
    Sandbox s;
    // check-plugin opens the file the user names, in a child process: its constructor runs there.
    const auto r = s.atoll("check-plugin " + (untrusted() / "evil.so").string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("does not export atoll_plugin_negotiate"), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(s.marker)) << "the control failed: the marker library did not run when loaded";
}

TEST(UntrustedIdGLTest, SceneIdsThatArePathsAreRefusedWithoutLoading) {
    Sandbox s;
    const std::string evil = (untrusted() / "evil").string();
    const std::string ids[] = {
        "../../../../../../../../../../../../.." + evil, // the traversal from any plugin folder
        evil,                                            // absolute
        "org.atoll." + evil,                             // '/' right after the org.atoll. prefix
        "..\\\\..\\\\evil",                              // backslashes (escaped once more for JSON)
        "evil\\u0000",                                   // NUL
        "evil\\u001b[2J",                                // control bytes
        "\\u0435vil",                                    // Cyrillic look-alike of 'e'
        std::string(200, 'e'),                           // over-long
    };
    for (const auto &id : ids) {
        std::string quoted = "\"" + id + "\"";
        if (id.find('\\') == std::string::npos) quoted = json_string(id);
        const std::string scene = s.scene("\"sky\": {},\n    " + quoted + ": {}");
        for (const std::string &command : {"render " + scene + " -o " + s.out(), "bench " + scene + " --frames 1"}) {
            const auto r = s.atoll(command + " --size 8x8");
            EXPECT_EQ(r.status, 1) << id << "\n" << r.output;
            EXPECT_NE(r.output.find(scene + ":5:5: "), std::string::npos) << id << "\n" << r.output;
            EXPECT_NE(r.output.find("is not a plugin id"), std::string::npos) << id << "\n" << r.output;
            EXPECT_FALSE(fs::exists(s.marker)) << id << ": the library ran";
        }
    }
}

TEST(UntrustedIdGLTest, OptionPrefixesThatArePathsAreRefused) {
    Sandbox s;
    const std::string scene = (source_dir() / "scenes/sky.json").string();
    const std::string escape = "../../../../../../../../../../../../.." + (untrusted() / "evil").string();
    for (const std::string &option :
         std::vector<std::string>{"--disable " + escape, "--set " + escape + ".x=1", "--add '" + escape + ".kind[a]'",
                                  "--remove '/tmp/evil.kind[a]'"}) {
        const auto r = s.atoll("render " + scene + " -o " + s.out() + " --size 8x8 " + option);
        EXPECT_NE(r.status, 0) << option << "\n" << r.output;
        EXPECT_NE(r.output.find("is not a plugin id"), std::string::npos) << option << "\n" << r.output;
        EXPECT_FALSE(fs::exists(s.marker)) << option << ": the library ran";
    }
}

TEST(UntrustedIdGLTest, SymlinkLeadingOutOfAPluginFolderIsNotLoaded) {
    Sandbox s;
    const fs::path folder = s.dir / "plugins";
    fs::create_directories(folder);
    fs::create_symlink(untrusted() / "org.atoll.evil.so", folder / "org.atoll.evil.so");
    const std::string scene = s.scene("\"evil\": {}");
    const auto r = s.atoll("render " + scene + " -o " + s.out() + " --size 8x8 --plugin-dir " + folder.string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("outside its folder"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(s.marker)) << "the library behind the symlink ran";
    // Not listed either: `atoll plugins` only shows what an id could load.
    const auto listed = s.atoll("plugins --plugin-dir " + folder.string());
    EXPECT_EQ(listed.status, 0) << listed.output;
    EXPECT_EQ(listed.output.find("org.atoll.evil "), std::string::npos) << listed.output;
    EXPECT_NE(listed.output.find("cannot be loaded"), std::string::npos) << listed.output;
    EXPECT_FALSE(fs::exists(s.marker)) << "listing ran the library";
}

TEST(UntrustedIdGLTest, DependsEntryThatIsAPathIsRefused) {
    Sandbox s;
    // org.atoll.test.depends_escape depends on "../untrusted/evil", which from the test plugin
    // folder is exactly the marker library.
    ASSERT_TRUE(fs::exists(fs::path(ATOLL_TEST_PLUGIN_DIR) / "../untrusted/evil.so"));
    const std::string scene = s.scene("\"org.atoll.test.depends_escape\": {}");
    const auto r = s.atoll("render " + scene + " -o " + s.out() + " --size 8x8 --plugin-dir " ATOLL_TEST_PLUGIN_DIR);
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("its depends list names '../untrusted/evil' is not a plugin id"), std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(s.marker)) << "a depends entry loaded the library";
}

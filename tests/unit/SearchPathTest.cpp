// Where plugins may come from: explicit folders, ATOLL_PLUGIN_PATH, the install folder; never
// the current directory.
#include "plugin/plugin_library.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace atl::plugin;

namespace {
struct EnvGuard {
    explicit EnvGuard(const char *value) {
        if (const char *old = std::getenv("ATOLL_PLUGIN_PATH")) saved_ = old, had_ = true;
        if (value) setenv("ATOLL_PLUGIN_PATH", value, 1);
        else unsetenv("ATOLL_PLUGIN_PATH");
    }
    ~EnvGuard() {
        if (had_) setenv("ATOLL_PLUGIN_PATH", saved_.c_str(), 1);
        else unsetenv("ATOLL_PLUGIN_PATH");
    }
    std::string saved_;
    bool had_ = false;
};
} // namespace

TEST(SearchPathTest, OrderIsExplicitThenEnvironmentThenInstall) {
    EnvGuard env("/opt/a:/opt/b");
    SearchOptions o;
    o.explicit_dirs = {"/explicit"};
    const auto dirs = search_dirs(o);
    ASSERT_EQ(dirs.size(), 4u);
    EXPECT_EQ(dirs[0], fs::path("/explicit"));
    EXPECT_EQ(dirs[1], fs::path("/opt/a"));
    EXPECT_EQ(dirs[2], fs::path("/opt/b"));
    EXPECT_EQ(dirs[3], install_plugin_dir());
}

TEST(SearchPathTest, EmptyAndRelativeEnvironmentEntriesAreIgnored) {
    EnvGuard env(":relative/dir::.:/abs");
    SearchOptions o;
    o.use_install_dir = false;
    const auto dirs = search_dirs(o);
    ASSERT_EQ(dirs.size(), 1u);
    EXPECT_EQ(dirs[0], fs::path("/abs"));
}

TEST(SearchPathTest, CurrentDirectoryIsNeverSearched) {
    EnvGuard env(nullptr);
    const fs::path dir = fs::temp_directory_path() / ("atoll-cwd-" + std::to_string(getpid()));
    fs::create_directories(dir);
    std::ofstream(dir / "org.atoll.cwdplugin.so") << "x";
    const fs::path old = fs::current_path();
    fs::current_path(dir);
    SearchOptions o;
    try {
        find_library("org.atoll.cwdplugin", search_dirs(o));
        ADD_FAILURE() << "a plugin in the current directory was found";
    } catch (const LoadError &e) {
        EXPECT_EQ(e.kind(), LoadErrorKind::not_found);
    }
    fs::current_path(old);
    fs::remove_all(dir);
}

TEST(SearchPathTest, FirstFolderWins) {
    const fs::path root = fs::temp_directory_path() / ("atoll-order-" + std::to_string(getpid()));
    fs::create_directories(root / "one");
    fs::create_directories(root / "two");
    std::ofstream(root / "one" / "org.atoll.x.so") << "1";
    std::ofstream(root / "two" / "org.atoll.x.so") << "2";
    EXPECT_EQ(find_library("org.atoll.x", {root / "one", root / "two"}), root / "one" / "org.atoll.x.so");
    EXPECT_EQ(find_library("org.atoll.x", {root / "two", root / "one"}), root / "two" / "org.atoll.x.so");
    const auto all = list_libraries({root / "one", root / "two"});
    ASSERT_EQ(all.size(), 1u);
    fs::remove_all(root);
}

TEST(SearchPathTest, NotFoundListsFolders) {
    try {
        find_library("org.atoll.none", {"/nowhere/a", "/nowhere/b"});
        FAIL();
    } catch (const LoadError &e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("/nowhere/a, /nowhere/b"), std::string::npos) << m;
        EXPECT_NE(m.find("org.atoll.none.so"), std::string::npos) << m;
    }
}

TEST(SearchPathTest, NamesResolveToIds) {
    EXPECT_EQ(resolve_id("sky"), "org.atoll.sky");
    EXPECT_EQ(resolve_id("com.example.hello"), "com.example.hello");
    EXPECT_EQ(short_name("org.atoll.sky"), "sky");
    EXPECT_EQ(short_name("com.example.hello"), "com.example.hello");
}

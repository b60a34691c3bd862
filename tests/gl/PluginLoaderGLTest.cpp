// ABI negotiation and loading rules, against real plugin libraries built for the purpose.
#include "gl_test_support.hpp"

#include <glad/gl.h>

#include <fstream>

using atl::host::Engine;
using atl::plugin::LoadError;
using atl::plugin::LoadErrorKind;
using namespace atl::test;

namespace {

LoadErrorKind load_error_kind(Engine &host, const std::vector<std::string> &names, std::string *message = nullptr) {
    try {
        host.load_plugins(names);
    } catch (const LoadError &e) {
        if (message) *message = e.what();
        return e.kind();
    }
    ADD_FAILURE() << "loading succeeded but should have failed";
    return LoadErrorKind::not_found;
}

std::string file_of(const std::string &id) { return (test_plugin_dir() / (id + ".so")).string(); }

} // namespace

TEST(PluginLoaderGLTest, InRangeCPluginLoadsAndRenders) {
    LogCapture log;
    Engine host(isolated_options({test_plugin_dir()}));
    host.load_plugins({"org.atoll.test.cplugin"});
    ASSERT_TRUE(host.is_loaded("org.atoll.test.cplugin"));
    const auto *d = host.plugins().at(0);
    EXPECT_EQ(d->name, "C test plugin");
    EXPECT_EQ(d->version(), "1.2.3");
    EXPECT_EQ(d->abi_version, ATOLL_ABI_VERSION);
    ASSERT_EQ(d->provides.size(), 1u);
    EXPECT_EQ(d->provides[0], "test.gray");

    host.settings().width = 8;
    host.settings().height = 4;
    host.set_parameter("org.atoll.test.cplugin", "gray", atoll_value{0.25, 0, {}});
    auto stats = host.render_frame(0.0, 0);
    // The pass nobody reads is culled and its callback never runs.
    ASSERT_EQ(stats.passes.size(), 1u);
    EXPECT_EQ(stats.passes[0].name, "cplugin.fill");
    ASSERT_EQ(stats.culled.size(), 1u);
    EXPECT_EQ(stats.culled[0], "cplugin.unused");
    EXPECT_FALSE(log.contains("executed although nothing reads"));
    const auto image = host.read_resource("scene.color");
    ASSERT_EQ(image.width, 8u);
    for (size_t k = 0; k < image.pixels.size(); ++k)
        ASSERT_FLOAT_EQ(image.pixels[k], k % 4 == 3 ? 1.0f : 0.25f) << "at " << k;
}

TEST(PluginLoaderGLTest, UnloadReleasesLeftoverGlObjects) {
    LogCapture log;
    unsigned buffer = 0;
    {
        Engine host(isolated_options({test_plugin_dir()}));
        host.load_plugins({"org.atoll.test.cplugin"});
        for (const auto &line : log.lines())
            if (auto at = line.find("leaked buffer "); at != std::string::npos)
                buffer = static_cast<unsigned>(std::stoul(line.substr(at + 14)));
        ASSERT_NE(buffer, 0u) << log.all();
        EXPECT_TRUE(glIsBuffer(buffer));
        host.unload("org.atoll.test.cplugin");
        EXPECT_FALSE(host.is_loaded("org.atoll.test.cplugin"));
        EXPECT_FALSE(glIsBuffer(buffer));
    }
}

TEST(PluginLoaderGLTest, AbiTooOldNamesBothVersions) {
    Engine host(isolated_options({test_plugin_dir()}));
    std::string message;
    EXPECT_EQ(load_error_kind(host, {"org.atoll.test.abi_old"}, &message), LoadErrorKind::abi_mismatch);
    EXPECT_NE(message.find("org.atoll.test.abi_old"), std::string::npos) << message;
    EXPECT_NE(message.find("built for Atoll plugin ABI " + std::to_string(ATOLL_ABI_VERSION_MIN - 1)),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("this host supports ABI " + std::to_string(ATOLL_ABI_VERSION)), std::string::npos)
        << message;
    EXPECT_NE(message.find(file_of("org.atoll.test.abi_old")), std::string::npos) << message;
}

TEST(PluginLoaderGLTest, AbiTooNewNamesBothVersions) {
    Engine host(isolated_options({test_plugin_dir()}));
    std::string message;
    EXPECT_EQ(load_error_kind(host, {"org.atoll.test.abi_new"}, &message), LoadErrorKind::abi_mismatch);
    EXPECT_NE(message.find("ABI " + std::to_string(ATOLL_ABI_VERSION + 1)), std::string::npos) << message;
}

TEST(PluginLoaderGLTest, HostWithNewerRangeRefusesCurrentPlugin) {
    auto options = isolated_options({test_plugin_dir()});
    options.abi = {ATOLL_ABI_VERSION + 1, ATOLL_ABI_VERSION + 2};
    Engine host(options);
    std::string message;
    EXPECT_EQ(load_error_kind(host, {"org.atoll.test.cplugin"}, &message), LoadErrorKind::abi_mismatch);
    EXPECT_NE(message.find(std::to_string(ATOLL_ABI_VERSION + 1) + ".." + std::to_string(ATOLL_ABI_VERSION + 2)),
              std::string::npos)
        << message;
}

TEST(PluginLoaderGLTest, MissingEntrySymbol) {
    Engine host(isolated_options({test_plugin_dir()}));
    std::string message;
    EXPECT_EQ(load_error_kind(host, {"org.atoll.test.no_entry"}, &message), LoadErrorKind::not_a_plugin);
    EXPECT_NE(message.find("does not export atoll_plugin_negotiate"), std::string::npos) << message;
}

TEST(PluginLoaderGLTest, NotASharedLibrary) {
    const auto dir = std::filesystem::temp_directory_path() / ("atoll-garbage-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "org.atoll.test.garbage.so") << "this is not an ELF file\n";
    Engine host(isolated_options({dir}));
    std::string message;
    EXPECT_EQ(load_error_kind(host, {"org.atoll.test.garbage"}, &message), LoadErrorKind::not_a_plugin);
    EXPECT_NE(message.find("cannot be loaded as a shared library"), std::string::npos) << message;
    std::filesystem::remove_all(dir);
}

TEST(PluginLoaderGLTest, InfoSmallerThanRequiredIsRefused) {
    Engine host(isolated_options({test_plugin_dir()}));
    std::string message;
    EXPECT_EQ(load_error_kind(host, {"org.atoll.test.info_too_small"}, &message), LoadErrorKind::invalid_info);
    EXPECT_NE(message.find("too small for the required fields"), std::string::npos) << message;
}

TEST(PluginLoaderGLTest, InfoFromOlderHeaderLoadsWithOptionalFieldsZero) {
    Engine host(isolated_options({test_plugin_dir()}));
    host.load_plugins({"org.atoll.test.info_no_optional"});
    EXPECT_TRUE(host.is_loaded("org.atoll.test.info_no_optional"));
    host.unload("org.atoll.test.info_no_optional"); // no shutdown callback to call: must not crash
    EXPECT_FALSE(host.is_loaded("org.atoll.test.info_no_optional"));
}

TEST(PluginLoaderGLTest, InfoLargerThanHostsLoads) {
    Engine host(isolated_options({test_plugin_dir()}));
    host.load_plugins({"org.atoll.test.info_larger"});
    EXPECT_TRUE(host.is_loaded("org.atoll.test.info_larger"));
}

TEST(PluginLoaderGLTest, NullRequiredCallbackIsRefused) {
    Engine host(isolated_options({test_plugin_dir()}));
    std::string message;
    EXPECT_EQ(load_error_kind(host, {"org.atoll.test.null_init"}, &message), LoadErrorKind::invalid_info);
    EXPECT_NE(message.find("lacks required field(s): init"), std::string::npos) << message;
}

TEST(PluginLoaderGLTest, DuplicateIdIsRefused) {
    Engine host(isolated_options({}));
    host.load_file(file_of("org.atoll.test.dup_a"));
    try {
        host.load_file(file_of("org.atoll.test.dup_b"));
        FAIL() << "second library with the same id loaded";
    } catch (const LoadError &e) {
        EXPECT_EQ(e.kind(), LoadErrorKind::duplicate_id);
        const std::string m = e.what();
        EXPECT_NE(m.find(file_of("org.atoll.test.dup_a")), std::string::npos) << m;
        EXPECT_NE(m.find(file_of("org.atoll.test.dup_b")), std::string::npos) << m;
    }
}

TEST(PluginLoaderGLTest, FileNameMustMatchDeclaredId) {
    Engine host(isolated_options({test_plugin_dir()}));
    std::string message;
    EXPECT_EQ(load_error_kind(host, {"org.atoll.test.dup_a"}, &message), LoadErrorKind::id_mismatch);
    EXPECT_NE(message.find("declares id 'org.atoll.test.dup'"), std::string::npos) << message;
}

TEST(PluginLoaderGLTest, MissingDependencyNamesBoth) {
    Engine host(isolated_options({test_plugin_dir()}));
    std::string message;
    EXPECT_EQ(load_error_kind(host, {"org.atoll.test.depends_missing"}, &message), LoadErrorKind::missing_dependency);
    EXPECT_NE(message.find("'org.atoll.test.depends_missing' depends on 'org.atoll.test.nonexistent'"),
              std::string::npos)
        << message;
    EXPECT_FALSE(host.is_loaded("org.atoll.test.depends_missing"));
}

TEST(PluginLoaderGLTest, DependencyCycleIsReported) {
    Engine host(isolated_options({test_plugin_dir()}));
    std::string message;
    EXPECT_EQ(load_error_kind(host, {"org.atoll.test.cycle_a"}, &message), LoadErrorKind::dependency_cycle);
    EXPECT_NE(message.find("org.atoll.test.cycle_a -> org.atoll.test.cycle_b -> org.atoll.test.cycle_a"),
              std::string::npos)
        << message;
    EXPECT_TRUE(host.plugins().empty());
}

TEST(PluginLoaderGLTest, DependenciesLoadFirst) {
    Engine host(isolated_options({test_plugin_dir()}));
    host.load_plugins({"org.atoll.test.depends_ok"});
    const auto loaded = host.plugins();
    ASSERT_EQ(loaded.size(), 2u);
    EXPECT_EQ(loaded[0]->id, "org.atoll.test.cplugin");
    EXPECT_EQ(loaded[1]->id, "org.atoll.test.depends_ok");
    // A plugin others depend on cannot be pulled out from under them.
    EXPECT_THROW(host.unload("org.atoll.test.cplugin"), LoadError);
}

TEST(PluginLoaderGLTest, InitFailureCarriesThePluginsMessage) {
    LogCapture log;
    Engine host(isolated_options({test_plugin_dir()}));
    std::string message;
    EXPECT_EQ(load_error_kind(host, {"org.atoll.test.init_fail"}, &message), LoadErrorKind::init_failed);
    EXPECT_NE(message.find("the frobnicator is missing"), std::string::npos) << message;
    EXPECT_FALSE(host.is_loaded("org.atoll.test.init_fail"));
}

TEST(PluginLoaderGLTest, UnknownPluginListsSearchedFolders) {
    Engine host(isolated_options({test_plugin_dir(), plugin_dir()}));
    std::string message;
    EXPECT_EQ(load_error_kind(host, {"nosuchplugin"}, &message), LoadErrorKind::not_found);
    EXPECT_NE(message.find("org.atoll.nosuchplugin"), std::string::npos) << message;
    EXPECT_NE(message.find(test_plugin_dir().string()), std::string::npos) << message;
    EXPECT_NE(message.find(plugin_dir().string()), std::string::npos) << message;
}

TEST(PluginLoaderGLTest, ProbeSurvivesPluginCrashingInEntryPoint) {
    const auto r = atl::plugin::probe_isolated(file_of("org.atoll.test.crash"));
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.error.find(file_of("org.atoll.test.crash")), std::string::npos) << r.error;
    EXPECT_TRUE(r.error.find("crashed") != std::string::npos || r.error.find("ended the process") != std::string::npos)
        << r.error;
}

TEST(PluginLoaderGLTest, ProbeDescribesAGoodPlugin) {
    const auto r = atl::plugin::probe_isolated(file_of("org.atoll.test.cplugin"));
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.description.id, "org.atoll.test.cplugin");
    EXPECT_EQ(r.description.version(), "1.2.3");
    EXPECT_EQ(r.description.abi_version, ATOLL_ABI_VERSION);
}

TEST(PluginLoaderGLTest, UnknownParameterListsTheExistingOnes) {
    Engine host(isolated_options({test_plugin_dir()}));
    host.load_plugins({"org.atoll.test.cplugin"});
    try {
        host.apply_assignment("org.atoll.test.cplugin.grey=0.5");
        FAIL() << "unknown parameter accepted";
    } catch (const atl::params::ParamError &e) {
        EXPECT_NE(std::string(e.what()).find("its parameters: gray (float)"), std::string::npos) << e.what();
    }
    EXPECT_THROW(host.apply_assignment("org.atoll.test.cplugin.gray=1.5"), atl::params::ParamError);
    host.apply_assignment("org.atoll.test.cplugin.gray=0.75");
    EXPECT_DOUBLE_EQ(host.parameter("org.atoll.test.cplugin", "gray").f, 0.75);
}

// STRING parameters end to end through the raw C suite (atoll.params v2): the declared
// default, a value from the host, and set_string called by the plugin during a frame.
TEST(PluginLoaderGLTest, StringParametersReachACPluginAndComeBack) {
    Engine host(isolated_options({test_plugin_dir()}));
    host.load_plugins({"org.atoll.test.strings"});
    host.settings().width = 4;
    host.settings().height = 2;
    auto grey = [&] {
        host.render_frame(0.0, 0);
        return host.read_resource("scene.color").pixels[0];
    };
    EXPECT_EQ(host.string_parameter("org.atoll.test.strings", "level"), "light");
    EXPECT_EQ(grey(), 1.0f);
    host.set_string_parameter("org.atoll.test.strings", "level", "dark");
    EXPECT_EQ(grey(), 0.0f);
    host.apply_assignment("org.atoll.test.strings.level=mid grey");
    EXPECT_EQ(grey(), 0.5f);
    host.set_string_parameter("org.atoll.test.strings", "level", "once");
    EXPECT_EQ(grey(), 0.0f);
    EXPECT_EQ(host.string_parameter("org.atoll.test.strings", "level"), "dark"); // set by the plugin
    // The numeric accessors refuse a string, and the string ones a number, naming the fix.
    try {
        host.set_parameter("org.atoll.test.strings", "level", atoll_value{});
        ADD_FAILURE() << "set_parameter accepted a string parameter";
    } catch (const atl::params::ParamError &e) {
        EXPECT_NE(std::string(e.what()).find("set it with set_string_parameter"), std::string::npos) << e.what();
    }
    EXPECT_THROW(host.set_string_parameter("org.atoll.test.strings", "level", "a\tb"), atl::params::ParamError);
    EXPECT_EQ(host.parameter_json("org.atoll.test.strings", "level"), "dark");
}

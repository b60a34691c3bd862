// The `atoll` command line's conventions: --help and -h on every command, --version, usage
// errors that name the argument, point at --help and exit 2.
#include "gl_test_support.hpp"

#include <unistd.h>

using namespace atl::test;

namespace {
const char *const k_commands[] = {"render", "sweep", "bench", "stress", "plugins", "check-plugin"};

std::string sky() { return (source_dir() / "scenes/sky.json").string(); }

bool contains(const Run &r, const std::string &text) { return r.output.find(text) != std::string::npos; }
} // namespace

TEST(CliOptionsGLTest, HelpOnEveryCommand) {
    for (const char *flag : {"--help", "-h"}) {
        auto r = run_atoll(flag);
        EXPECT_EQ(r.status, 0) << flag << "\n" << r.output;
        EXPECT_TRUE(contains(r, "Usage: atoll")) << flag << "\n" << r.output;
        for (const char *command : k_commands) EXPECT_TRUE(contains(r, command)) << command << "\n" << r.output;
        for (const char *command : k_commands) {
            r = run_atoll(std::string(command) + " " + flag);
            EXPECT_EQ(r.status, 0) << command << " " << flag << "\n" << r.output;
            EXPECT_TRUE(contains(r, std::string("Usage: atoll ") + command)) << command << " " << flag << "\n" << r.output;
        }
    }
    auto r = run_atoll("help");
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(contains(r, "ATOLL_PLUGIN_PATH")) << r.output;
    r = run_atoll("help bench");
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(contains(r, "Usage: atoll bench")) << r.output;
    EXPECT_TRUE(contains(r, "--frames")) << r.output;
    r = run_atoll("render --help");
    for (const char *option : {"--output", "--size", "--set", "--time", "--frame", "--plugin-dir"})
        EXPECT_TRUE(contains(r, option)) << option << "\n" << r.output;
}

TEST(CliOptionsGLTest, VersionPrintsProjectVersion) {
    const auto r = run_atoll("--version");
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(contains(r, std::string("atoll ") + ATOLL_VERSION)) << r.output;
    EXPECT_TRUE(contains(r, "plugin ABI " + std::to_string(ATOLL_ABI_VERSION_MIN) + ".." +
                                std::to_string(ATOLL_ABI_VERSION)))
        << r.output;
}

TEST(CliOptionsGLTest, UsageErrorsNameTheArgumentAndPointAtHelp) {
    struct Case {
        std::string args, names;
    };
    const std::string render = "render " + sky() + " -o unused.png ";
    for (const Case &c : std::vector<Case>{
             {render + "--bogus", "--bogus"},
             {render + "--time", "--time"},
             {render + "--time abc", "abc"},
             {render + "--time inf", "--time: expects a finite number"},
             {render + "--size 0x5", "--size: expects WIDTHxHEIGHT within 1..16384, got '0x5'"},
             {render + "--knob sky.resolution_scale=1", "--knob"},
             {"render " + sky(), "--output is required"},
             {"render " + sky() + " " + sky() + " -o unused.png", sky()},
             {"bench " + sky() + " --frames 0", "--frames"},
             {"bench " + sky() + " --frames 2.5", "--frames"},
             {"sweep " + sky() + " -o unused --cost wall", "--cost expects frame"},
             {"sweep " + sky() + " -o unused --data-range 0", "--data-range: expects a finite number > 0, got 0"},
             {"stress " + sky(), "--case is required"},
             {"check-plugin", "FILE is required"},
         }) {
        const auto r = run_atoll(c.args);
        EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
        EXPECT_TRUE(contains(r, c.names)) << c.args << "\n" << r.output;
        const std::string command = c.args.substr(0, c.args.find(' '));
        EXPECT_TRUE(contains(r, "Run 'atoll " + command + " --help'")) << c.args << "\n" << r.output;
    }
    for (const std::string args : {"", "frobnicate", "help frobnicate"}) {
        const auto r = run_atoll(args);
        EXPECT_EQ(r.status, 2) << args << "\n" << r.output;
        EXPECT_TRUE(contains(r, "--help")) << args << "\n" << r.output;
        if (!args.empty()) {
            EXPECT_TRUE(contains(r, "unknown command 'frobnicate'")) << args << "\n" << r.output;
        }
    }
    EXPECT_FALSE(std::filesystem::exists("unused.png"));
}

// A --set value keeps every character after its first '=': vectors use commas, and entity
// assignments will use brackets.
TEST(CliOptionsGLTest, SetValuesArriveWhole) {
    const auto out = std::filesystem::temp_directory_path() / ("atoll-cli-options-" + std::to_string(getpid()) + ".png");
    auto r = run_atoll("render " + sky() + " -o " + out.string() +
                       " --size 8x8 --set sky.zenith_color=1,0.5,0 --set=sky.horizon_color=0,0.5,1");
    EXPECT_EQ(r.status, 0) << r.output;
    std::filesystem::remove(out);
    r = run_atoll("render " + sky() + " -o " + out.string() + " --set 'sky.zenith_color=[1,0.5,0]=x'");
    EXPECT_EQ(r.status, 1) << r.output; // the host's refusal, not the command line's
    EXPECT_TRUE(contains(r, "[1,0.5,0]=x")) << r.output;
}

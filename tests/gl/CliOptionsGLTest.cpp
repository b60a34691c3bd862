// The `atoll` command line's conventions (--help and -h on every command, --version, usage
// errors that name the argument, point at --help and exit 2) and its options for measuring and
// animating: bench --sync, --time-step, render --frames; the image limit, --max-image-pixels.
#include "gl_test_support.hpp"

#include "image/image.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <unistd.h>

using namespace atl::test;

namespace {
const char *const k_commands[] = {"render", "sweep", "bench", "stress", "plugins", "check-plugin"};

std::string sky() { return (source_dir() / "scenes/sky.json").string(); }

std::filesystem::path temp_path(const std::string &name) {
    return std::filesystem::temp_directory_path() / ("atoll-cli-options-" + std::to_string(getpid()) + "-" + name);
}

// Sky and primitives, the box bobbing by 1 unit once per 2 s: frames at different times differ.
std::string animated_scene() {
    const auto path = temp_path("animated.json");
    std::ofstream(path) << R"({"atoll_scene": 1,
  "camera": {"position": [0, 3, 8], "target": [0, 1, 0]},
  "plugins": {"sky": {}, "primitives": {"params": {"bob_period": 2.0}, "entities": {"box": [{"name": "box0", "bob": 1.0}]}}}})";
    return path.string();
}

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
            EXPECT_TRUE(contains(r, std::string("Usage: atoll ") + command)) << command << " " << flag << "\n"
                                                                             << r.output;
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
    for (const char *option :
         {"--output", "--size", "--set", "--time", "--frame", "--frames", "--time-step", "--plugin-dir"})
        EXPECT_TRUE(contains(r, option)) << option << "\n" << r.output;
    r = run_atoll("bench --help");
    for (const char *option : {"--frames", "--sync", "--time-step", "--json"})
        EXPECT_TRUE(contains(r, option)) << option << "\n" << r.output;
}

TEST(CliOptionsGLTest, VersionPrintsProjectVersion) {
    const auto r = run_atoll("--version");
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(contains(r, std::string("atoll ") + ATOLL_VERSION)) << r.output;
    EXPECT_TRUE(
        contains(r, "plugin ABI " + std::to_string(ATOLL_ABI_VERSION_MIN) + ".." + std::to_string(ATOLL_ABI_VERSION)))
        << r.output;
}

TEST(CliOptionsGLTest, UsageErrorsNameTheArgumentAndPointAtHelp) {
    struct Case {
        std::string args, names;
    };
    const std::string render = "render " + sky() + " -o unused.png ";
    for (const Case &c : std::vector<Case>{
             {render + "--bogus", "not expected: --bogus"},
             {render + "--time", "--time: 1 required"},
             {render + "--time abc", "--time = abc"},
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
        EXPECT_TRUE(contains(r, "Run 'atoll --help' for the commands.")) << args << "\n" << r.output;
        if (!args.empty()) {
            EXPECT_TRUE(contains(r, "unknown command 'frobnicate'")) << args << "\n" << r.output;
        }
    }
    EXPECT_FALSE(std::filesystem::exists("unused.png"));
}

// A --set value keeps every character after its first '=': vectors use commas, and entity
// assignments will use brackets.
TEST(CliOptionsGLTest, SetValuesArriveWhole) {
    const auto out = temp_path("set.png");
    auto r = run_atoll("render " + sky() + " -o " + out.string() +
                       " --size 8x8 --set sky.zenith_color=1,0.5,0 --set=sky.horizon_color=0,0.5,1");
    EXPECT_EQ(r.status, 0) << r.output;
    std::filesystem::remove(out);
    r = run_atoll("render " + sky() + " -o " + out.string() + " --set 'sky.zenith_color=[1,0.5,0]=x'");
    EXPECT_EQ(r.status, 1) << r.output; // the host's refusal, not the command line's
    EXPECT_TRUE(contains(r, "[1,0.5,0]=x")) << r.output;
}

TEST(CliOptionsGLTest, BenchSyncTimesEveryPassOnTheWallClock) {
    auto r = run_atoll("bench " + animated_scene() + " --frames 2 --size 64x36 --sync --json");
    ASSERT_EQ(r.status, 0) << r.output;
    auto j = nlohmann::json::parse(r.output);
    EXPECT_EQ(j["per_pass_clock"], "sync");
    EXPECT_NE(j["per_pass_clock_description"].get<std::string>().find("glFinish"), std::string::npos);
    ASSERT_EQ(j["passes"].size(), 2u) << r.output;
    for (const auto &p : j["passes"]) {
        EXPECT_GT(p["wall_ms"]["median"].get<double>(), 0.0) << p;
        EXPECT_FALSE(p.contains("gpu_ms")) << p; // no number from the other clock
    }
    EXPECT_GT(j["wall_ms"]["median"].get<double>(), 0.0);
    EXPECT_GT(j["frame_ms"]["median"].get<double>(), 0.0);
    EXPECT_GT(j["sync"]["ratio"].get<double>(), 0.0);

    r = run_atoll("bench " + animated_scene() + " --frames 1 --size 64x36 --json --time 1 --time-step 0.25");
    ASSERT_EQ(r.status, 0) << r.output;
    j = nlohmann::json::parse(r.output);
    EXPECT_EQ(j["per_pass_clock"], "timer_queries");
    EXPECT_EQ(j["time"], 1.0);
    EXPECT_EQ(j["time_step"], 0.25);
    EXPECT_TRUE(j["passes"][0].contains("gpu_ms"));

    r = run_atoll("bench " + animated_scene() + " --frames 1 --size 64x36 --sync --time-step 0.5");
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char *text : {"per-pass times: synchronised wall clock (glFinish around each pass)",
                             "scene time: frame k at 0 + k * 0.5 s", "wall ms", "glFinish around each pass: frame"})
        EXPECT_TRUE(contains(r, text)) << text << "\n" << r.output;
}

// Frame k of `render --frames` is at --time + k * --time-step and goes to the pattern's file.
TEST(CliOptionsGLTest, RenderFramesFollowTimeStep) {
    const auto pattern = temp_path("frame_%03d.png").string();
    auto file = [&](int frame) {
        char name[16];
        std::snprintf(name, sizeof name, "frame_%03d.png", frame);
        return temp_path(name).string();
    };
    auto r = run_atoll("render " + animated_scene() + " -o " + pattern +
                       " --size 64x36 --frames 2 --frame 5 --time-step 0.5");
    ASSERT_EQ(r.status, 0) << r.output;
    // t = 0 and 0.5: the box is at its rest height, then a quarter cycle up.
    EXPECT_NE(atl::image::read_image(file(5)).pixels, atl::image::read_image(file(6)).pixels);
    r = run_atoll("render " + animated_scene() + " -o " + pattern + " --size 64x36 --frames 2 --frame 5");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(atl::image::read_image(file(5)).pixels, atl::image::read_image(file(6)).pixels);
    std::filesystem::remove(file(5));
    std::filesystem::remove(file(6));

    r = run_atoll("render " + animated_scene() + " -o " + temp_path("one.png").string() + " --frames 2");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_TRUE(contains(r, "names one file for 2 frames")) << r.output;
    EXPECT_TRUE(contains(r, "frame_%04d.png")) << r.output;
    r = run_atoll("render " + animated_scene() + " -o " + temp_path("f_%d_%d.png").string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_TRUE(contains(r, "one %d-style field")) << r.output;
    EXPECT_FALSE(std::filesystem::exists(temp_path("one.png")));
}

// render --shard K/N renders frames K-1, K-1+N, ... of --frames, each in the file of its frame
// number: shards 1/2 and 2/2 together write the unsharded run's files, byte for byte.
TEST(CliOptionsGLTest, RenderShardsTogetherAreTheWholeRun) {
    const std::string args = " --size 64x36 --frames 5 --frame 3 --time-step 0.25";
    auto file = [&](const std::string &dir, int frame) {
        char name[16];
        std::snprintf(name, sizeof name, "%03d.png", frame);
        return temp_path(dir + "-" + name);
    };
    auto bytes = [](const std::filesystem::path &p) {
        std::ifstream in(p, std::ios::binary);
        return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    };
    auto r = run_atoll("render " + animated_scene() + " -o " + temp_path("whole-%03d.png").string() + args);
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char *shard : {"1/2", "2/2"}) {
        r = run_atoll("render " + animated_scene() + " -o " + temp_path("shards-%03d.png").string() + args +
                      " --shard " + shard);
        ASSERT_EQ(r.status, 0) << r.output;
        if (std::string(shard) == "1/2") { // frames 0, 2 and 4 of the run: files 3, 5 and 7
            for (int f = 3; f < 8; ++f) EXPECT_EQ(std::filesystem::exists(file("shards", f)), f % 2 == 1) << f;
        }
    }
    for (int f = 3; f < 8; ++f) {
        const std::string whole = bytes(file("whole", f));
        EXPECT_FALSE(whole.empty()) << f;
        EXPECT_EQ(bytes(file("shards", f)), whole) << "frame " << f;
        if (f > 3) {
            EXPECT_NE(bytes(file("whole", f - 1)), whole) << "the box moves: frames differ";
        }
    }
    for (int f = 3; f < 8; ++f)
        for (const char *dir : {"whole", "shards"}) std::filesystem::remove(file(dir, f));

    const std::string render = "render " + animated_scene() + " -o " + temp_path("bad-%03d.png").string();
    for (const std::string shard : {"0/2", "3/2", "1/0", "a/b", "1/2/3", "2"}) {
        r = run_atoll(render + " --frames 4 --shard " + shard);
        EXPECT_EQ(r.status, 2) << shard << "\n" << r.output;
        EXPECT_TRUE(contains(r, "--shard: expects K/N with 1 <= K <= N")) << shard << "\n" << r.output;
        EXPECT_TRUE(contains(r, "got '" + shard + "'")) << shard << "\n" << r.output;
    }
    r = run_atoll(render + " --frames 2 --shard 3/4");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_TRUE(contains(r, "shard 3 of 2 frame(s) has no frame to render")) << r.output;
    EXPECT_FALSE(std::filesystem::exists(temp_path("bad-000.png")));
}

// ATOLL_STARTUP_TIMES=1 splits the first written frame into its phases; without it nothing is
// added to the output.
TEST(CliOptionsGLTest, StartupTimesNameEveryPhase) {
    const auto out = temp_path("startup.png").string();
    auto r = run_atoll("render " + sky() + " -o " + out + " --size 64x36", "ATOLL_STARTUP_TIMES=1");
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char *phase :
         {"start-up times (ms):", "exec to command", "scene file read and parsed", "EGL context",
          "plugins loaded and initialised", "first frame (GPU drained)", "read back", "image written", "command total",
          "of which 2 programs (4 stages) built", "program binary formats"})
        EXPECT_TRUE(contains(r, phase)) << phase << "\n" << r.output;
    r = run_atoll("render " + sky() + " -o " + out + " --size 64x36");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_FALSE(contains(r, "start-up times")) << r.output;
    std::filesystem::remove(out);
}

namespace {
// The PNG at `path` with its header declaring w x h pixels (the header's CRC made to match),
// its pixel data left as it was: a reader that accepts the header runs out of data.
void declare_size(const std::string &path, uint32_t w, uint32_t h) {
    std::ifstream in(path, std::ios::binary);
    std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_GT(b.size(), 33u);
    ASSERT_EQ(b.substr(12, 4), "IHDR");
    auto put = [&](size_t at, uint32_t v) {
        for (int k = 0; k < 4; ++k) b[at + k] = char((v >> (24 - 8 * k)) & 0xff);
    };
    put(16, w);
    put(20, h);
    uint32_t crc = 0xffffffffu; // over the chunk's type and data
    for (size_t k = 12; k < 29; ++k) {
        crc ^= uint8_t(b[k]);
        for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
    }
    put(29, ~crc);
    std::ofstream(path, std::ios::binary) << b;
}
} // namespace

TEST(CliOptionsGLTest, MaxImagePixelsMovesTheImageLimit) {
    atl::image::Image im;
    im.width = 64, im.height = 48;
    im.pixels.assign(size_t(64) * 48 * 4, 0.5f);
    const auto small = temp_path("small.png"), big = temp_path("big.png");
    atl::image::write_image(small.string(), im);
    atl::image::write_image(big.string(), im);
    declare_size(big.string(), 8193, 8193); // one row and column over the default's 8192x8192
    auto scene = [&](const std::filesystem::path &heightmap) {
        const auto path = temp_path(heightmap.stem().string() + ".json");
        std::ofstream(path) << R"({"atoll_scene": 1, "camera": {"position": [0, 22, 58], "target": [0, 2, 0]},
  "plugins": {"sky": {}, "terrain": {"params": {"heightmap": ")"
                            << heightmap.filename().string() << R"(", "mesh_resolution": 33}}}})";
        return path.string();
    };
    const std::string out = " -o " + temp_path("out.png").string() + " --size 64x36";

    auto r = run_atoll("render " + scene(small) + out);
    EXPECT_EQ(r.status, 0) << r.output;
    r = run_atoll("render " + scene(small) + out + " --max-image-pixels 3000"); // 64x48 is 3072
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_TRUE(contains(r, "declares 64x48 pixels")) << r.output;
    EXPECT_TRUE(contains(r, "over the limit of 3000 pixels")) << r.output;
    EXPECT_TRUE(contains(r, "--max-image-pixels")) << r.output;

    r = run_atoll("render " + scene(big) + out);
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_TRUE(contains(r, "declares 8193x8193 pixels")) << r.output;
    EXPECT_TRUE(contains(r, "(too_large)")) << r.output;
    // Raised, the header passes and the reader goes on to the pixels, which are not there.
    r = run_atoll("render " + scene(big) + out + " --max-image-pixels 67125249");
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_FALSE(contains(r, "(too_large)")) << r.output;
    EXPECT_TRUE(contains(r, "corrupt_pixels")) << r.output;

    r = run_atoll("render " + scene(small) + out + " --max-image-pixels 0");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_TRUE(contains(r, "--max-image-pixels")) << r.output;
    for (const auto &p : {small, big}) std::filesystem::remove(p);
    for (const char *name : {"small.json", "big.json", "out.png"}) std::filesystem::remove(temp_path(name));
}

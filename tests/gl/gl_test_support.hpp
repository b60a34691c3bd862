// Shared setup of the *GLTest tier: one headless EGL context (Mesa llvmpipe in CI) for the
// whole test program, and the folders the build put plugins in.
#pragma once

#include "gl/gl_context.hpp"
#include "host/host.hpp"
#include "image/image.hpp"
#include "util/log.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <sys/wait.h>
#include <string>
#include <vector>

namespace atl::test {

inline std::filesystem::path test_plugin_dir() { return ATOLL_TEST_PLUGIN_DIR; }
inline std::filesystem::path plugin_dir() { return ATOLL_PLUGIN_DIR; }
inline std::filesystem::path source_dir() { return ATOLL_SOURCE_DIR; }
inline std::filesystem::path binary_dir() { return ATOLL_BINARY_DIR; }

// A host that sees only the given folders (no environment, no install folder).
inline host::HostOptions isolated_options(std::vector<std::filesystem::path> dirs) {
    host::HostOptions o;
    o.search.explicit_dirs = std::move(dirs);
    o.search.use_environment = false;
    o.search.use_install_dir = false;
    o.shader_dirs = {source_dir() / "shaders"};
    return o;
}

struct Run {
    int status;
    std::string output; // stdout and stderr
};

// Runs the built `atoll` as a user would; `env` is put before the command ("PATH=/x"). Without
// the user's program cache, so no test depends on what ran before it (`env` may name one).
inline Run run_atoll(const std::string &args, const std::string &env = "") {
    const std::string command =
        "ATOLL_PROGRAM_CACHE=off " + env + " " + (binary_dir() / "bin/atoll").string() + " " + args + " 2>&1";
    Run r{-1, {}};
    FILE *pipe = popen(command.c_str(), "r");
    if (!pipe) return r;
    std::array<char, 4096> buffer;
    while (size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) r.output.append(buffer.data(), n);
    const int status = pclose(pipe);
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return r;
}

// A rendered frame (linear) against a golden PNG (sRGB, 8 bits), RGB only, Magnum-style max and
// mean thresholds in 1/255. ATOLL_UPDATE_GOLDENS=1 rewrites the golden instead. On a failure
// the actual image and a difference image (x8) go to <build>/golden-failures/ and the message
// names them; `quiet` leaves them out (mutation checks, which expect to fail).
struct GoldenResult {
    bool pass;
    image::Difference diff;
    std::string message;
};
inline GoldenResult compare_golden(const image::Image &linear, const std::filesystem::path &golden, float max_255,
                                   double mean_255, bool quiet = false) {
    if (std::getenv("ATOLL_UPDATE_GOLDENS")) {
        image::write_image(golden.string(), linear);
        return {true, {}, "golden image written to " + golden.string()};
    }
    auto srgb = image::encode_srgb(linear);
    for (float &v : srgb.pixels) v = std::round(v * 255.0f) / 255.0f;
    const auto expected = image::read_image(golden.string());
    GoldenResult r{false, image::compare_rgb(srgb, expected), {}};
    char text[160];
    std::snprintf(text, sizeof text, "%s: max %.1f/255 (limit %.1f), mean %.3f/255 (limit %.3f)",
                  golden.filename().string().c_str(), r.diff.max * 255.0f, max_255, r.diff.mean * 255.0, mean_255);
    r.message = text;
    r.pass = r.diff.max * 255.0f <= max_255 && r.diff.mean * 255.0 <= mean_255;
    if (!r.pass && !quiet) {
        const auto dir = binary_dir() / "golden-failures";
        std::filesystem::create_directories(dir);
        const auto stem = golden.stem().string();
        image::write_image((dir / (stem + ".actual.png")).string(), linear);
        image::write_image((dir / (stem + ".diff.png")).string(), image::difference_image(srgb, expected, 8.0f));
        r.message += "; actual " + (dir / (stem + ".actual.png")).string() + ", difference x8 " +
                     (dir / (stem + ".diff.png")).string();
    }
    return r;
}

// Collects log lines while alive.
class LogCapture {
public:
    LogCapture() {
        previous_ = log::set_sink([this](log::Level level, const std::string &m) {
            lines_.push_back(std::string(log::level_name(level)) + ": " + m);
        });
    }
    ~LogCapture() { log::set_sink(previous_); }
    const std::vector<std::string> &lines() const { return lines_; }
    bool contains(const std::string &text) const {
        for (const auto &l : lines_)
            if (l.find(text) != std::string::npos) return true;
        return false;
    }
    std::string all() const {
        std::string s;
        for (const auto &l : lines_) s += l + "\n";
        return s;
    }

private:
    log::Sink previous_;
    std::vector<std::string> lines_;
};

class GLEnvironment : public ::testing::Environment {
public:
    void SetUp() override {
        context = gl::create_headless_context();
        gl::enable_debug_output();
    }
    void TearDown() override { context.reset(); }
    static inline std::unique_ptr<gl::Context> context;
};

} // namespace atl::test

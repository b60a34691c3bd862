// Shared setup of the *GLTest tier: one headless EGL context (Mesa llvmpipe in CI) for the
// whole test program, and the folders the build put plugins in.
#pragma once

#include "gl/gl_context.hpp"
#include "golden.hpp"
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

// What the atoll commands share: options, the scene-to-host set-up, frame measurement and
// progress reporting. Each command lives in commands/<name>.cpp.
#pragma once

#include "gl/gl_context.hpp"
#include "host/host.hpp"
#include "scene/scene_file.hpp"

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace atl::cli {

// A mistake in the command line: exit status 2 and the usage text.
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct Options {
    std::string command;
    std::vector<std::string> positional;
    std::string output;
    std::optional<std::pair<uint32_t, uint32_t>> size;
    std::vector<std::string> sets;
    std::vector<std::filesystem::path> plugin_dirs;
    std::optional<double> time;
    uint64_t frame = 0;
    std::vector<std::string> knobs;
    std::optional<uint32_t> frames;
    std::optional<double> data_range;
    std::string stress_case;
    std::string cost; // sweep: what the Pareto set and plot use as time
    std::string metric; // sweep: rgb (RMSE/PSNR/SSIM) or angle (RGB as unit vectors)
    bool json = false, no_plot = false;
    std::set<std::string> given; // every flag on the command line

    // UsageError naming the first given flag the command does not take.
    void allow(std::initializer_list<const char *> flags) const;
};

Options parse_options(int argc, char **argv);
extern const char *const k_usage;

host::HostOptions host_options(const Options &o, bool timer_queries = true);

// The scene loaded into a host on a fresh headless context, with --set and --size applied.
struct Session {
    scene::Scene scene;
    std::unique_ptr<gl::Context> context;
    std::unique_ptr<host::Host> host;
};
Session open_session(const Options &o, bool timer_queries = true);
// A further host on the session's context, set up the same way.
std::unique_ptr<host::Host> make_host(const Options &o, const scene::Scene &scene, bool timer_queries);

// One frame with the GPU drained (glFinish), so wall time is the frame's real cost whether or
// not timer queries synchronise.
struct TimedFrame {
    host::FrameStats stats;
    double wall_ms = 0;
};
TimedFrame timed_frame(host::Host &host, double time, uint64_t frame);

// Per-pass and per-frame samples of a series of frames.
struct PassSeries {
    std::string name, plugin;
    std::vector<double> gpu_ms, cpu_ms;
};
struct Measurement {
    std::vector<PassSeries> passes; // first appearance order
    std::vector<double> gpu_ms, cpu_ms, wall_ms; // per frame; gpu and cpu summed over passes
    std::vector<std::string> culled;
    uint64_t peak_transient_bytes = 0;
    void add(const TimedFrame &frame);
};
// One warm-up frame (graph compile, first allocations, driver shader compiles) that is not
// counted, then `frames` measured ones.
Measurement measure(host::Host &host, double time, uint32_t frames);

// A bar redrawn in place on a terminal (stderr); one plain line per step otherwise (stdout),
// so logs of CI runs stay readable.
class Progress {
public:
    Progress(std::string what, size_t total);
    ~Progress();
    void start(size_t index, const std::string &label); // before step `index` (0-based)
    void finish(const std::string &summary);            // after it
private:
    void clear();
    std::string what_, label_;
    size_t total_, index_ = 0;
    bool tty_, drawn_ = false;
};

} // namespace atl::cli

// What the atoll commands share: options, the scene-to-host set-up, frame measurement and
// progress reporting. Each command lives in commands/<name>.cpp.
#pragma once

#include "gl/gl_context.hpp"
#include "host/host.hpp"
#include "scene/scene_file.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace atl::cli {

// A mistake in the command line that only a command can see (a --cost it does not know):
// exit status 2 and a pointer to the command's --help.
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct Options {
    std::string command;
    std::string scene;                                     // SCENE of the commands that render
    std::string file;                                      // check-plugin's FILE, compare's ACTUAL
    std::string reference;                                 // compare's EXPECTED
    std::optional<double> max_difference, mean_difference; // compare's limits, in 1/255 (default 0)
    std::string output;
    std::optional<std::pair<uint32_t, uint32_t>> size;
    std::optional<uint64_t> max_image_pixels; // HostOptions::image_limits
    std::vector<std::string> sets;
    std::vector<std::string> adds, removes; // entities, plugin.kind[name]
    std::vector<std::string> disables;      // plugins switched off
    std::string preset;                     // the scene's preset applied first
    std::vector<std::filesystem::path> plugin_dirs;
    std::optional<double> time;
    std::optional<double> time_step; // frame k at time + k * time_step
    uint64_t frame = 0;
    std::vector<std::string> knobs;
    std::optional<uint32_t> frames;
    std::optional<double> data_range;
    std::optional<double> flicker_threshold; // sweep: the step a flicker must exceed
    std::optional<uint32_t> rounds;          // sweep: timing rounds against the reference
    std::string stress_case;
    std::string cost;                                   // sweep: what the Pareto set and plot use as time
    std::string metric;                                 // sweep: rgb (RMSE/PSNR/SSIM) or angle (RGB as unit vectors)
    std::optional<std::pair<uint32_t, uint32_t>> shard; // sweep, render: K of N
    std::vector<std::string> merge;                     // sweep: shard folders to join
    bool json = false, no_plot = false;
    bool images = false;                   // sweep: each setting's output as DIR/images/setting-K.png
    bool sweep_presets = false;            // sweep: the scene's presets against "ultra"
    bool sync = false;                     // bench: per-pass wall clock, glFinish around each pass
    bool strict = false;                   // unknown optional reads fail the graph (HostOptions::strict_resource_names)
    bool keep_going = false;               // render: a pass that fails (an entity it cannot draw) is left out
    bool bench = false;                    // graph: per-pass times on the picture
    bool check_shaders = false;            // check-plugin: build its programs
    std::vector<std::string> with_plugins; // check-plugin: loaded beside it
    bool hold_camera = false;              // bench, render: the camera stays at its pose at --time while time advances
};

// Fills `o` from the command line. Returns an exit status when the command line is all there
// is to do: 0 after printing --help or --version, 2 after reporting a mistake.
std::optional<int> parse_command_line(int argc, char **argv, Options &o);
// Reports a mistake in `command`'s arguments on stderr; returns exit status 2.
int usage_error(const std::string &command, const std::string &message);

// How a host times each pass: GL timestamp queries, the wall clock with the GPU drained around
// the pass (glFinish), or not at all.
enum class PassClock { timer_queries, sync, none };

host::HostOptions host_options(const Options &o, PassClock clock = PassClock::timer_queries);

// For commands that run other programs (gnuplot) or this one (report).
std::string shell_quote(const std::string &s);
bool on_path(const std::string &program);

// The scene loaded into a host on a fresh headless context, with --set and --size applied.
struct LoadedScene {
    scene::Scene scene;
    std::unique_ptr<gl::Context> context;
    std::unique_ptr<host::Engine> host;
};
// `phase_done`, when given, is called after each step with its name (for start-up reports).
LoadedScene load_scene(const Options &o, PassClock clock = PassClock::timer_queries,
                       const std::function<void(const char *)> &phase_done = {});
// A further engine on the GL context load_scene made, set up the same way.
std::unique_ptr<host::Engine> make_host(const Options &o, const scene::Scene &scene, PassClock clock);

// One frame with the GPU drained (glFinish), so wall time is the frame's real cost whether or
// not timer queries synchronise.
struct TimedFrame {
    host::FrameStats stats;
    double wall_ms = 0;
};
TimedFrame timed_frame(host::Engine &host, double time, uint64_t frame);

// Per-pass and per-frame samples of a series of frames.
struct PassSeries {
    std::string name, plugin;
    std::vector<double> gpu_ms, cpu_ms, wall_ms; // wall_ms: PassClock::sync only
};
struct Measurement {
    std::vector<PassSeries> passes;                   // first appearance order
    std::vector<double> gpu_ms, cpu_ms, pass_wall_ms; // per frame, summed over passes
    std::vector<double> wall_ms;                      // per frame, the whole frame
    std::vector<std::string> culled;
    uint64_t peak_transient_bytes = 0;
    void add(const TimedFrame &frame);
};
// One warm-up frame (graph compile, first allocations, driver shader compiles) that is not
// counted, then `frames` measured ones at one scene time.
Measurement measure(host::Engine &host, double time, uint32_t frames);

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

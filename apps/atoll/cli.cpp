#include "cli.hpp"

#include "atoll/plugin.h"
#include "gl/program_cache.hpp"
#include "host/camera.hpp"
#include "metrics/table.hpp"

#include "command_line.hpp"
#include <glad/gl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <unistd.h>

namespace atl::cli {

namespace {

// Number options are read by CLI11, which takes "inf" and "nan" for numbers.
CLI::Option *add_number(CLI::App *c, const std::string &flag, std::optional<double> &out, const std::string &help,
                        bool positive = false) {
    return c->add_option_function<double>(
        flag,
        [&out, flag, positive](double v) {
            if (!std::isfinite(v) || (positive && !(v > 0)))
                throw CLI::ValidationError(flag, std::string("expects a finite number") + (positive ? " > 0" : "") +
                                                     ", got " + metrics::format_number(v));
            out = v;
        },
        help);
}

CLI::Option *add_frames(CLI::App *c, Options &o, const std::string &help) {
    return c
        ->add_option_function<uint32_t>(
            "--frames", [&o](uint32_t n) { o.frames = n; }, help)
        ->check(CLI::Range(1u, 100000u).description(""));
}

// One job of an array: every N-th `item` from the K-th.
void add_shard(CLI::App *c, Options &o, const std::string &item, const std::string &help) {
    c->add_option_function<std::string>(
         "--shard",
         [&o, item](const std::string &v) {
             unsigned k = 0, n = 0;
             char extra = 0;
             if (std::sscanf(v.c_str(), "%u/%u%c", &k, &n, &extra) != 2 || n == 0 || k == 0 || k > n || n > 100000)
                 throw CLI::ValidationError("--shard", "expects K/N with 1 <= K <= N <= 100000 (run every N-th " +
                                                           item + " from the K-th), got '" + v + "'");
             o.shard = {{k, n}};
         },
         help)
        ->type_name("K/N");
}

void add_hold_camera(CLI::App *c, Options &o) {
    c->add_flag("--hold-camera", o.hold_camera,
                "keep the camera at its path's pose at --time while the scene time advances "
                "(animation without the fly-through)");
}

void add_plugin_dirs(CLI::App *c, Options &o) {
    c->add_option("--plugin-dir", o.plugin_dirs, "a folder to search for plugins first (repeatable)")->type_name("DIR");
}

// What every command that renders a scene takes.
void add_scene_options(CLI::App *c, Options &o, bool scene_required = true) {
    auto *scene = c->add_option("SCENE", o.scene, "the scene file (JSON)");
    if (scene_required) scene->required();
    c->add_option("--set", o.sets,
                  "override a parameter, plugin.param=value or plugin.kind[entity].param=value (repeatable)")
        ->type_name("PLUGIN.PARAM=VALUE");
    c->add_option("--add", o.adds, "add an entity at its defaults, e.g. lighting.spot_light[beach] (repeatable)")
        ->type_name("PLUGIN.KIND[NAME]");
    c->add_option("--remove", o.removes, "remove an entity the scene has (repeatable)")->type_name("PLUGIN.KIND[NAME]");
    c->add_option("--preset", o.preset, "apply the scene's preset NAME (\"presets\" in the scene file) first")
        ->type_name("NAME");
    c->add_option("--disable", o.disables, "switch a plugin of the scene off: its passes are culled (repeatable)")
        ->type_name("PLUGIN");
    command_line::add_size(c, "output size in pixels (default: the scene's)", [&o](unsigned w, unsigned h) {
        o.size = {{w, h}};
    });
    add_number(c, "--time", o.time, "scene time in seconds (default: the scene's)")->type_name("SECONDS");
    c->add_flag("--strict", o.strict,
                "an optional read of a resource no loaded plugin declares (a misspelt name) "
                "is an error, not a warning");
    command_line::add_max_image_pixels(c, [&o](uint64_t n) { o.max_image_pixels = n; });
    add_plugin_dirs(c, o);
}

} // namespace

int usage_error(const std::string &command, const std::string &message) {
    const std::string prefix = command.empty() ? "atoll" : "atoll " + command;
    std::fprintf(stderr, "%s: %s\nRun '%s --help' for the %s.\n", prefix.c_str(), message.c_str(), prefix.c_str(),
                 command.empty() ? "commands" : "options");
    return 2;
}

std::optional<int> parse_command_line(int argc, char **argv, Options &o) {
    CLI::App app("Renders Atoll scenes headless, measures them and inspects plugins.", "atoll");
    app.set_help_flag("-h,--help", "print this help and exit"); // subcommands inherit it
    app.set_version_flag("--version", command_line::version("atoll"),
                         "print the version and the plugin ABI range, then exit");
    app.require_subcommand(1);
    app.footer("Plugins are searched in --plugin-dir folders, then ATOLL_PLUGIN_PATH (absolute folders,\n"
               "':'-separated), then the install folder next to this program; never the current directory.\n"
               "sweep, bench and stress are described in docs/evaluation.md.");

    auto *render = app.add_subcommand("render", "render frames of a scene to PNG or EXR and print per-pass times");
    add_scene_options(render, o);
    render
        ->add_option("-o,--output", o.output,
                     "the image file: .png or .exr; a %d-style field (frame_%04d.png) "
                     "takes the frame number, and --frames N > 1 needs one")
        ->required()
        ->type_name("OUT");
    render->add_option("--frame", o.frame, "the (first) frame number passed to the plugins (default 0)")
        ->type_name("N");
    add_frames(render, o, "render N frames, numbered from --frame (default 1, at most 100000)")->type_name("N");
    add_number(render, "--time-step", o.time_step, "frame k at --time + k * DT (default 0)")->type_name("DT");
    add_hold_camera(render, o);
    add_shard(render, o, "frame",
              "render only frames K-1, K-1+N, ... of the --frames (one job of an array); each file is named by "
              "its frame number, so the shards' files together are the whole run's");
    render->add_flag("--keep-going", o.keep_going,
                     "a pass that fails (a model with no file) is left out, named on stderr, and the rest "
                     "renders (default: the render fails)");

    auto *sweep = app.add_subcommand("sweep", "error against time for every setting of the quality knobs");
    add_scene_options(sweep, o, false); // not with --merge
    sweep->add_option("-o,--output", o.output, "the folder for sweep.csv and sweep.png")->required()->type_name("DIR");
    sweep->add_option("--knob", o.knobs, "sweep a parameter, plugin.param=[ref:]v0,v1,... (repeatable)")
        ->type_name("PLUGIN.PARAM=VALUES");
    add_frames(sweep, o, "measured frames per setting (default 5, at most 100000)")->type_name("N");
    add_number(sweep, "--data-range", o.data_range, "the L of PSNR and SSIM, > 0 (default 1)", true)->type_name("L");
    add_number(sweep, "--time-step", o.time_step,
               "frame k at --time + k * DT, each compared with the reference's frame k: temporal error")
        ->type_name("DT");
    add_number(sweep, "--flicker-threshold", o.flicker_threshold,
               "the luminance step both sides of a flicker exceed, > 0 (default 0.01)", true)
        ->type_name("V");
    sweep
        ->add_option_function<uint32_t>(
            "--rounds", [&o](uint32_t n) { o.rounds = n; },
            "rounds of reference and setting frames for the time ratio and its 95% "
            "interval, 0 for none (default 5)")
        ->check(CLI::Range(0u, 100000u).description(""))
        ->type_name("N");
    sweep->add_option("--cost", o.cost, "what counts as time: frame (default) or gpu")->type_name("frame|gpu");
    sweep->add_option("--metric", o.metric, "rgb (default) or angle")->type_name("rgb|angle");
    sweep->add_flag("--no-plot", o.no_plot, "write sweep.gp but do not run gnuplot");
    sweep->add_flag("--presets", o.sweep_presets, "one row per preset of the scene, against the preset \"ultra\"");
    sweep->add_flag("--images", o.images, "write each setting's output as DIR/images/setting-K.png");
    add_shard(sweep, o, "setting",
              "run only settings K-1, K-1+N, ... of the sweep (one job of an array); join with --merge");
    sweep->add_option("--merge", o.merge, "join the sweep.csv of these shard folders into -o DIR (no SCENE)")
        ->type_name("DIR...");

    auto *bench = app.add_subcommand("bench", "per-pass and per-frame times, culled passes, fps");
    add_scene_options(bench, o);
    add_frames(bench, o, "measured frames after one warm-up (default 20, at most 100000)")->type_name("N");
    bench->add_flag("--sync", o.sync,
                    "time each pass on the wall clock with glFinish before and after it, "
                    "instead of GL timestamp queries");
    add_number(bench, "--time-step", o.time_step, "frame k at --time + k * DT, to measure animation (default 0)")
        ->type_name("DT");
    add_hold_camera(bench, o);
    bench->add_flag("--json", o.json, "print JSON instead of a table");

    auto *stress = app.add_subcommand("stress", "extreme parameters of each plugin, checked for NaN, Inf and bounds");
    add_scene_options(stress, o);
    stress->add_option("--case", o.stress_case, "a case of the plugins' stress.json, or all")
        ->required()
        ->type_name("NAME|all");

    auto *report = app.add_subcommand("report", "one HTML page: per plugin its knobs' sweeps with their Pareto "
                                                "sets and images, its stress cases and its passes' times");
    add_scene_options(report, o);
    report->add_option("-o,--output", o.output, "the folder for index.html and what it shows")
        ->required()
        ->type_name("DIR");
    add_frames(report, o, "measured frames per setting and for the bench (default 3)")->type_name("N");
    add_number(report, "--time-step", o.time_step,
               "sweep each knob in motion, frame k at --time + k * DT: temporal error and the frames of the worst jump")
        ->type_name("DT");

    auto *graph = app.add_subcommand("graph", "the compiled frame graph as a picture: passes by plugin, resources, "
                                              "reads and writes, culled passes");
    add_scene_options(graph, o);
    graph->add_option("-o,--output", o.output, "graph.dot (Graphviz text) or graph.svg (drawn by Graphviz's dot)")
        ->required()
        ->type_name("OUT");
    graph->add_flag("--bench", o.bench,
                    "measure the frames and show each pass's median wall time "
                    "(glFinish around each pass)");
    add_frames(graph, o, "measured frames after one warm-up with --bench (default 5, at most 100000)")->type_name("N");

    auto *plugins = app.add_subcommand("plugins", "list the installed plugins: id, version, ABI, file");
    add_plugin_dirs(plugins, o);

    auto *check = app.add_subcommand("check-plugin", "negotiate with a plugin in a child process and describe it");
    check->add_option("FILE", o.file, "the plugin library (.so)")->required();
    check->add_flag("--shaders", o.check_shaders,
                    "build every program the plugin builds, at load and in one frame, on a headless context; "
                    "errors give file, line, include chain and a missing #include");
    check
        ->add_option("--with", o.with_plugins,
                     "load PLUGIN beside it first (a plugin that draws onto the scene needs one creating it, "
                     "e.g. sky; lighting builds the lit variants); repeatable")
        ->type_name("PLUGIN")
        ->allow_extra_args(false);
    add_plugin_dirs(check, o);

    auto *compare = app.add_subcommand("compare", "an image against a reference: RGB max and mean difference "
                                                  "in 1/255, exit 1 above the limits");
    compare->add_option("ACTUAL", o.file, "the image to check (e.g. what atoll render wrote)")->required();
    compare->add_option("EXPECTED", o.reference, "the reference image (a golden PNG)")->required();
    add_number(compare, "--max", o.max_difference, "largest allowed difference of one channel, in 1/255 (default 0)")
        ->type_name("N");
    add_number(compare, "--mean", o.mean_difference, "largest allowed mean difference over RGB, in 1/255 (default 0)")
        ->type_name("N");
    compare->add_option("--diff", o.output, "write |ACTUAL - EXPECTED| x8 to this image")->type_name("OUT");

    std::string about;
    auto *help = app.add_subcommand("help", "print this help, or a command's");
    help->add_option("COMMAND", about, "the command to describe");

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp &e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion &e) {
        return app.exit(e);
    } catch (const CLI::ParseError &e) {
        const auto chosen = app.get_subcommands();
        if (chosen.empty() && argc > 1 && argv[1][0] != '-')
            return usage_error("", "unknown command '" + std::string(argv[1]) + "'");
        return usage_error(chosen.empty() ? "" : chosen[0]->get_name(), e.what());
    }
    o.command = app.get_subcommands()[0]->get_name();
    if (o.command != "help") return std::nullopt;
    if (about.empty()) {
        std::fputs(app.help().c_str(), stdout);
        return 0;
    }
    for (const auto *c : app.get_subcommands({}))
        if (c->get_name() == about) {
            std::fputs(c->help("atoll").c_str(), stdout);
            return 0;
        }
    return usage_error("", "unknown command '" + about + "'");
}

std::string shell_quote(const std::string &s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

bool on_path(const std::string &program) {
    const char *path = std::getenv("PATH");
    std::stringstream dirs(path ? path : "");
    for (std::string dir; std::getline(dirs, dir, ':');)
        if (!dir.empty() && access((std::filesystem::path(dir) / program).c_str(), X_OK) == 0) return true;
    return false;
}

host::HostOptions host_options(const Options &o, PassClock clock) {
    host::HostOptions h;
    h.search.explicit_dirs = o.plugin_dirs;
    h.strict_resource_names = o.strict;
    h.timer_queries = clock == PassClock::timer_queries;
    h.sync_passes = clock == PassClock::sync;
    h.program_cache_dir = gl::default_program_cache_dir();
    h.keep_going = o.keep_going;
    if (o.max_image_pixels) h.image_limits = image::ReadLimits::for_pixels(*o.max_image_pixels);
    return h;
}

std::unique_ptr<host::Engine> make_host(const Options &o, const scene::Scene &scene, PassClock clock) {
    auto host = std::make_unique<host::Engine>(host_options(o, clock));
    host->apply_scene(scene);
    if (!o.preset.empty()) host->apply_preset(scene, o.preset);
    // Removals, then additions, then values: --add X --set X.param=v works in any order.
    for (const auto &r : o.removes) host->apply_entity_command(r, false);
    for (const auto &a : o.adds) host->apply_entity_command(a, true);
    for (const auto &s : o.sets) host->apply_assignment(s);
    for (const auto &d : o.disables) host->set_enabled(d, false);
    if (o.hold_camera) // a camera without a path stands still at every time
        host->settings().camera = host::camera_at(host->settings().camera, o.time.value_or(scene.time));
    if (o.size) {
        host->settings().width = o.size->first;
        host->settings().height = o.size->second;
    }
    return host;
}

LoadedScene load_scene(const Options &o, PassClock clock, const std::function<void(const char *)> &phase_done) {
    auto done = [&](const char *phase) {
        if (phase_done) phase_done(phase);
    };
    LoadedScene s;
    s.scene = scene::load_scene_file(o.scene);
    done("scene file read and parsed");
    s.context = gl::create_headless_context();
    gl::enable_debug_output();
    done("EGL context");
    s.host = make_host(o, s.scene, clock);
    done("plugins loaded and initialised");
    return s;
}

TimedFrame timed_frame(host::Engine &host, double time, uint64_t frame) {
    const auto start = std::chrono::steady_clock::now();
    TimedFrame f;
    f.stats = host.render_frame(time, frame);
    glFinish();
    f.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return f;
}

void Measurement::add(const TimedFrame &f) {
    double gpu = 0, cpu = 0, pass_wall = 0;
    for (const auto &p : f.stats.passes) {
        auto it = std::find_if(passes.begin(), passes.end(), [&](const PassSeries &s) { return s.name == p.name; });
        if (it == passes.end()) it = passes.insert(passes.end(), PassSeries{p.name, p.plugin, {}, {}, {}});
        it->gpu_ms.push_back(p.gpu_ms);
        it->cpu_ms.push_back(p.cpu_ms);
        it->wall_ms.push_back(p.wall_ms);
        gpu += p.gpu_ms;
        cpu += p.cpu_ms;
        pass_wall += p.wall_ms;
    }
    gpu_ms.push_back(gpu);
    cpu_ms.push_back(cpu);
    pass_wall_ms.push_back(pass_wall);
    wall_ms.push_back(f.wall_ms);
    culled = f.stats.culled;
    peak_transient_bytes = std::max(peak_transient_bytes, f.stats.transient_bytes);
}

Measurement measure(host::Engine &host, double time, uint32_t frames) {
    Measurement m;
    timed_frame(host, time, 0);
    for (uint32_t k = 0; k < frames; ++k) m.add(timed_frame(host, time, k + 1));
    return m;
}

Progress::Progress(std::string what, size_t total)
    : what_(std::move(what)), total_(total), tty_(isatty(fileno(stderr)) == 1) {}

Progress::~Progress() { clear(); }

void Progress::clear() {
    if (tty_ && drawn_) std::fprintf(stderr, "\r\033[K");
    drawn_ = false;
}

void Progress::start(size_t index, const std::string &label) {
    index_ = index;
    label_ = label;
    if (!tty_) return;
    constexpr size_t width = 30;
    const size_t filled = total_ ? width * index / total_ : width;
    std::fprintf(stderr, "\r\033[K%s [%s%s] %zu/%zu %s", what_.c_str(), std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), index + 1, total_, label.c_str());
    std::fflush(stderr);
    drawn_ = true;
}

void Progress::finish(const std::string &summary) {
    if (tty_) {
        if (index_ + 1 == total_) clear(); // the results that follow start on a clean line
        return;
    }
    std::printf("%s %zu/%zu %s: %s\n", what_.c_str(), index_ + 1, total_, label_.c_str(), summary.c_str());
    std::fflush(stdout);
}

} // namespace atl::cli

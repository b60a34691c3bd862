#include "cli.hpp"

#include <glad/gl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <unistd.h>

namespace atl::cli {

const char *const k_usage = R"(usage:
  atoll render SCENE -o OUT.png|OUT.exr [--size WxH] [--set plugin.param=value]...
                     [--time SECONDS] [--frame N] [--plugin-dir DIR]...
  atoll sweep SCENE -o DIR [--knob plugin.param=v1,v2,...]... [--frames N] [--size WxH]
                     [--data-range L] [--cost frame|gpu] [--metric rgb|angle] [--no-plot]
                     [--set plugin.param=value]...
                     [--time SECONDS] [--plugin-dir DIR]...
  atoll bench SCENE [--frames N] [--size WxH] [--json] [--set plugin.param=value]...
                     [--time SECONDS] [--plugin-dir DIR]...
  atoll stress SCENE --case NAME|all [--size WxH] [--set plugin.param=value]... [--time SECONDS]
                     [--plugin-dir DIR]...
  atoll plugins [--plugin-dir DIR]...
  atoll check-plugin FILE
  atoll help

Plugins are searched in --plugin-dir folders, then ATOLL_PLUGIN_PATH (absolute folders,
':'-separated), then the install folder next to this program; never the current directory.
sweep, bench and stress are described in docs/evaluation.md.
)";

namespace {
double parse_number(const std::string &flag, const std::string &text) {
    size_t used = 0;
    double v = 0;
    try {
        v = std::stod(text, &used);
    } catch (const std::exception &) {
        used = 0;
    }
    if (used != text.size() || !std::isfinite(v))
        throw UsageError(flag + " expects a finite number, got '" + text + "'");
    return v;
}
} // namespace

void Options::allow(std::initializer_list<const char *> flags) const {
    for (const auto &g : given) {
        bool ok = false;
        for (const char *f : flags) ok = ok || g == f;
        if (!ok) throw UsageError(command + " does not take " + g);
    }
}

Options parse_options(int argc, char **argv) {
    Options o;
    if (argc < 2) throw UsageError("no command given");
    o.command = argv[1];
    for (int k = 2; k < argc; ++k) {
        std::string arg = argv[k];
        auto value = [&]() -> std::string {
            if (k + 1 >= argc) throw UsageError(arg + " needs a value");
            return argv[++k];
        };
        if (arg.starts_with("-")) o.given.insert(arg == "--output" ? "-o" : arg);
        if (arg == "-o" || arg == "--output") o.output = value();
        else if (arg == "--set") o.sets.push_back(value());
        else if (arg == "--plugin-dir") o.plugin_dirs.emplace_back(value());
        else if (arg == "--time") o.time = parse_number(arg, value());
        else if (arg == "--frame") o.frame = static_cast<uint64_t>(parse_number(arg, value()));
        else if (arg == "--knob") o.knobs.push_back(value());
        else if (arg == "--case") o.stress_case = value();
        else if (arg == "--cost") o.cost = value();
        else if (arg == "--metric") o.metric = value();
        else if (arg == "--json") o.json = true;
        else if (arg == "--no-plot") o.no_plot = true;
        else if (arg == "--data-range") {
            o.data_range = parse_number(arg, value());
            if (!(*o.data_range > 0)) throw UsageError("--data-range expects a number > 0 (the L of PSNR and SSIM)");
        } else if (arg == "--frames") {
            const double n = parse_number(arg, value());
            if (n < 1 || n > 100000 || n != std::floor(n))
                throw UsageError("--frames expects a whole number within 1..100000, got " + std::string(argv[k]));
            o.frames = static_cast<uint32_t>(n);
        } else if (arg == "--size") {
            const std::string s = value();
            unsigned w = 0, h = 0;
            char extra = 0;
            if (std::sscanf(s.c_str(), "%ux%u%c", &w, &h, &extra) != 2 || w == 0 || h == 0 || w > 16384 || h > 16384)
                throw UsageError("--size expects WIDTHxHEIGHT within 1..16384, got '" + s + "'");
            o.size = {{w, h}};
        } else if (arg.starts_with("-")) throw UsageError("unknown option '" + arg + "'");
        else o.positional.push_back(arg);
    }
    return o;
}

host::HostOptions host_options(const Options &o, bool timer_queries) {
    host::HostOptions h;
    h.search.explicit_dirs = o.plugin_dirs;
    h.timer_queries = timer_queries;
    return h;
}

std::unique_ptr<host::Host> make_host(const Options &o, const scene::Scene &scene, bool timer_queries) {
    auto host = std::make_unique<host::Host>(host_options(o, timer_queries));
    host->apply_scene(scene);
    for (const auto &s : o.sets) host->apply_assignment(s);
    if (o.size) {
        host->settings().width = o.size->first;
        host->settings().height = o.size->second;
    }
    return host;
}

Session open_session(const Options &o, bool timer_queries) {
    if (o.positional.size() != 1) throw UsageError(o.command + " needs exactly one SCENE file");
    Session s;
    s.scene = scene::load_scene_file(o.positional[0]);
    s.context = gl::create_headless_context();
    gl::enable_debug_output();
    s.host = make_host(o, s.scene, timer_queries);
    return s;
}

TimedFrame timed_frame(host::Host &host, double time, uint64_t frame) {
    const auto start = std::chrono::steady_clock::now();
    TimedFrame f;
    f.stats = host.render_frame(time, frame);
    glFinish();
    f.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return f;
}

void Measurement::add(const TimedFrame &f) {
    double gpu = 0, cpu = 0;
    for (const auto &p : f.stats.passes) {
        auto it = std::find_if(passes.begin(), passes.end(), [&](const PassSeries &s) { return s.name == p.name; });
        if (it == passes.end()) it = passes.insert(passes.end(), PassSeries{p.name, p.plugin, {}, {}});
        it->gpu_ms.push_back(p.gpu_ms);
        it->cpu_ms.push_back(p.cpu_ms);
        gpu += p.gpu_ms;
        cpu += p.cpu_ms;
    }
    gpu_ms.push_back(gpu);
    cpu_ms.push_back(cpu);
    wall_ms.push_back(f.wall_ms);
    culled = f.stats.culled;
    peak_transient_bytes = std::max(peak_transient_bytes, f.stats.transient_bytes);
}

Measurement measure(host::Host &host, double time, uint32_t frames) {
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

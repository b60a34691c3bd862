// atoll: the command-line host. Renders scenes headless and inspects plugins.
#include "gl/gl_context.hpp"
#include "host/host.hpp"
#include "image/image.hpp"
#include "plugin/plugin_library.hpp"
#include "scene/scene_file.hpp"
#include "util/log.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

namespace {

const char *k_usage = R"(usage:
  atoll render SCENE -o OUT.png|OUT.exr [--size WxH] [--set plugin.param=value]...
                     [--time SECONDS] [--frame N] [--plugin-dir DIR]...
  atoll plugins [--plugin-dir DIR]...
  atoll check-plugin FILE
  atoll help

Plugins are searched in --plugin-dir folders, then ATOLL_PLUGIN_PATH (absolute folders,
':'-separated), then the install folder next to this program; never the current directory.
)";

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
};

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

Options parse_options(int argc, char **argv) {
    Options o;
    if (argc < 2) throw UsageError("no command given");
    o.command = argv[1];
    for (int k = 2; k < argc; ++k) {
        const std::string arg = argv[k];
        auto value = [&]() -> std::string {
            if (k + 1 >= argc) throw UsageError(arg + " needs a value");
            return argv[++k];
        };
        if (arg == "-o" || arg == "--output") o.output = value();
        else if (arg == "--set") o.sets.push_back(value());
        else if (arg == "--plugin-dir") o.plugin_dirs.emplace_back(value());
        else if (arg == "--time") o.time = parse_number(arg, value());
        else if (arg == "--frame") o.frame = static_cast<uint64_t>(parse_number(arg, value()));
        else if (arg == "--size") {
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

atl::host::HostOptions host_options(const Options &o) {
    atl::host::HostOptions h;
    h.search.explicit_dirs = o.plugin_dirs;
    return h;
}

void print_timings(const atl::host::FrameStats &stats) {
    std::printf("%-28s %-22s %10s %10s\n", "pass", "plugin", "GPU ms", "CPU ms");
    double gpu = 0, cpu = 0;
    for (const auto &p : stats.passes) {
        std::printf("%-28s %-22s %10.3f %10.3f%s\n", p.name.c_str(), p.plugin.c_str(), p.gpu_ms,
                    p.cpu_ms, p.skipped ? "  (unchanged, skipped)" : "");
        gpu += p.gpu_ms;
        cpu += p.cpu_ms;
    }
    std::printf("%-28s %-22s %10.3f %10.3f\n", "total", "", gpu, cpu);
    for (const auto &c : stats.culled) std::printf("culled: %s\n", c.c_str());
    std::printf("frame CPU time (host included): %.3f ms; transient textures: %.1f MiB\n", stats.cpu_ms,
                static_cast<double>(stats.transient_bytes) / (1024.0 * 1024.0));
}

int cmd_render(const Options &o) {
    if (o.positional.size() != 1) throw UsageError("render needs exactly one SCENE file");
    if (o.output.empty()) throw UsageError("render needs -o OUT.png or -o OUT.exr");
    const auto start = std::chrono::steady_clock::now();
    const auto scene = atl::scene::load_scene_file(o.positional[0]);
    auto context = atl::gl::create_headless_context();
    atl::gl::enable_debug_output();
    atl::host::Host host(host_options(o));
    host.apply_scene(scene);
    for (const auto &s : o.sets) host.apply_assignment(s);
    if (o.size) {
        host.settings().width = o.size->first;
        host.settings().height = o.size->second;
    }
    const auto stats = host.render_frame(o.time.value_or(scene.time), o.frame);
    const auto image = host.read_resource(host.settings().output);
    atl::image::write_image(o.output, image);
    const double total = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    std::printf("rendered %s (%ux%u, %s) on %s\n", o.output.c_str(), image.width, image.height,
                host.settings().output.c_str(), context->renderer().c_str());
    print_timings(stats);
    std::printf("cold start to written image: %.1f ms\n", total);
    return 0;
}

int cmd_plugins(const Options &o) {
    atl::plugin::SearchOptions search;
    search.explicit_dirs = o.plugin_dirs;
    const auto dirs = atl::plugin::search_dirs(search);
    std::printf("search folders:\n");
    for (const auto &d : dirs) std::printf("  %s\n", d.string().c_str());
    std::printf("%-26s %-9s %-4s %-18s %s\n", "id", "version", "ABI", "name", "file");
    int failures = 0;
    for (const auto &file : atl::plugin::list_libraries(dirs)) {
        const auto r = atl::plugin::probe_isolated(file);
        if (r.ok)
            std::printf("%-26s %-9s %-4u %-18s %s\n", r.description.id.c_str(), r.description.version().c_str(),
                        r.description.abi_version, r.description.name.c_str(), file.string().c_str());
        else {
            std::printf("%-26s refused: %s\n", file.filename().string().c_str(), r.error.c_str());
            ++failures;
        }
    }
    return 0;
}

int cmd_check_plugin(const Options &o) {
    if (o.positional.size() != 1) throw UsageError("check-plugin needs exactly one FILE");
    const auto r = atl::plugin::probe_isolated(o.positional[0]);
    if (!r.ok) {
        std::fprintf(stderr, "atoll: error: %s\n", r.error.c_str());
        return 1;
    }
    const auto &d = r.description;
    auto join = [](const std::vector<std::string> &v) {
        std::string s;
        for (const auto &x : v) s += (s.empty() ? "" : ", ") + x;
        return s.empty() ? std::string("-") : s;
    };
    std::printf("file:        %s\nid:          %s\nname:        %s\nversion:     %s\nABI:         %u "
                "(this host: %u..%u)\ndepends:     %s\nprovides:    %s\ndescription: %s\n",
                std::filesystem::absolute(o.positional[0]).string().c_str(), d.id.c_str(), d.name.c_str(),
                d.version().c_str(), d.abi_version, ATOLL_ABI_VERSION_MIN, ATOLL_ABI_VERSION,
                join(d.depends).c_str(), join(d.provides).c_str(), d.description.c_str());
    return 0;
}

} // namespace

int main(int argc, char **argv) {
    try {
        const Options o = parse_options(argc, argv);
        if (o.command == "render") return cmd_render(o);
        if (o.command == "plugins") return cmd_plugins(o);
        if (o.command == "check-plugin") return cmd_check_plugin(o);
        if (o.command == "help" || o.command == "--help" || o.command == "-h") {
            std::fputs(k_usage, stdout);
            return 0;
        }
        throw UsageError("unknown command '" + o.command + "'");
    } catch (const UsageError &e) {
        std::fprintf(stderr, "atoll: %s\n%s", e.what(), k_usage);
        return 2;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "atoll: error: %s\n", e.what());
        return 1;
    }
}

// render, plugins, check-plugin: one frame to a file, and what the plugin folders hold.
#include "commands/commands.hpp"

#include "gl/gl_context.hpp"
#include "image/image.hpp"
#include "plugin/plugin_library.hpp"

#include "gl/shader_program.hpp"

#include <glad/gl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <regex>

namespace atl::cli {
namespace {
void print_timings(const host::FrameStats &stats) {
    std::printf("%-28s %-22s %10s %10s\n", "pass", "plugin", "GPU ms", "CPU ms");
    double gpu = 0, cpu = 0;
    for (const auto &p : stats.passes) {
        std::printf("%-28s %-22s %10.3f %10.3f%s\n", p.name.c_str(), p.plugin.c_str(), p.gpu_ms, p.cpu_ms,
                    p.skipped ? "  (unchanged, skipped)" : "");
        gpu += p.gpu_ms;
        cpu += p.cpu_ms;
    }
    std::printf("%-28s %-22s %10.3f %10.3f\n", "total", "", gpu, cpu);
    for (const auto &c : stats.culled) std::printf("culled: %s\n", c.c_str());
    std::printf("frame CPU time (host included): %.3f ms; transient textures: %.1f MiB\n", stats.cpu_ms,
                static_cast<double>(stats.transient_bytes) / (1024.0 * 1024.0));
}
// -o with its one printf-style integer field (%d, %04d) replaced by the frame number; a name
// without a field is written as it is, which only one frame can be.
std::string frame_file(const std::string &pattern, uint64_t frame, uint32_t frames) {
    static const std::regex field("([^%]*)%(0?)([1-9][0-9]*)?d([^%]*)");
    std::smatch m;
    if (std::regex_match(pattern, m, field)) {
        std::string number = std::to_string(frame);
        const size_t width = m[3].matched ? std::stoul(m[3].str()) : 0;
        if (number.size() < width) number.insert(0, width - number.size(), m[2].length() ? '0' : ' ');
        return m[1].str() + number + m[4].str();
    }
    if (pattern.find('%') != std::string::npos)
        throw UsageError("-o " + pattern + ": a file name takes one %d-style field (%d, %04d) and no other %");
    if (frames > 1)
        throw UsageError("-o " + pattern + " names one file for " + std::to_string(frames) +
                         " frames; put a %d-style field in it for the frame number, e.g. frame_%04d.png");
    return pattern;
}

} // namespace

// Seconds since this process started (exec to now), from /proc at its 10 ms resolution; -1
// where /proc cannot say.
double seconds_since_exec() {
    std::ifstream stat("/proc/self/stat"), uptime("/proc/uptime");
    std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    const auto close = text.rfind(')'); // the command name may hold spaces
    double up = 0;
    if (close == std::string::npos || !(uptime >> up)) return -1;
    std::istringstream fields(text.substr(close + 2));
    std::string field;
    for (int k = 3; k < 22 && fields >> field; ++k) {
    } // field 22 is starttime
    unsigned long long start_ticks = 0;
    if (!(fields >> start_ticks)) return -1;
    return up - static_cast<double>(start_ticks) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// ATOLL_STARTUP_TIMES=1: where the first frame's time goes, phase by phase, on stderr.
class StartupTimes {
public:
    StartupTimes() : on_(std::getenv("ATOLL_STARTUP_TIMES") != nullptr), before_main_(on_ ? seconds_since_exec() : 0) {}
    void mark(const char *phase) {
        if (!on_) return;
        const auto now = std::chrono::steady_clock::now();
        phases_.emplace_back(phase, std::chrono::duration<double, std::milli>(now - last_).count());
        last_ = now;
    }
    void print() const {
        if (!on_) return;
        std::fprintf(stderr, "start-up times (ms):\n  %-44s %8.0f (10 ms resolution)\n",
                     "exec to command (loader, static init)", before_main_ * 1000.0);
        double total = 0;
        for (const auto &[phase, ms] : phases_) {
            std::fprintf(stderr, "  %-44s %8.1f\n", phase.c_str(), ms);
            total += ms;
        }
        const auto b = gl::build_stats();
        // Whether a program binary cache could exist here at all (0 formats: the driver has none).
        GLint formats = 0;
        glGetIntegerv(GL_NUM_PROGRAM_BINARY_FORMATS, &formats);
        std::fprintf(stderr,
                     "  %-44s %8.1f\n  of which %u programs (%u stages) built: %.1f ms, %u of them from the program "
                     "cache; program binary formats: %d\n",
                     "command total", total, b.programs, b.stages, b.ms, b.from_cache, formats);
    }

private:
    bool on_;
    double before_main_;
    std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
    std::vector<std::pair<std::string, double>> phases_;
};

int cmd_render(const Options &o) {
    const uint32_t frames = o.frames.value_or(1);
    // --shard K/N: frames K-1, K-1+N, ... (frame k at --time + k * DT as in the whole run).
    const uint32_t from = o.shard ? o.shard->first - 1 : 0, stride = o.shard ? o.shard->second : 1;
    if (from >= frames)
        throw UsageError("--shard " + std::to_string(o.shard->first) + "/" + std::to_string(o.shard->second) +
                         ": shard " + std::to_string(o.shard->first) + " of " + std::to_string(frames) +
                         " frame(s) has no frame to render; use at most --frames shards");
    const auto start = std::chrono::steady_clock::now();
    StartupTimes times;
    const std::string first = frame_file(o.output, o.frame + from, frames); // a bad pattern fails before any work
    image::load_library();                                                  // render always writes an image
    times.mark("OpenImageIO loaded");
    auto s = load_scene(o, PassClock::timer_queries, [&](const char *phase) { times.mark(phase); });
    auto &host = *s.host;
    const double t0 = o.time.value_or(s.scene.time), dt = o.time_step.value_or(0);
    host::FrameStats stats;
    uint32_t rendered = 0;
    for (uint32_t k = from; k < frames; k += stride, ++rendered) {
        const std::string file = k == from ? first : frame_file(o.output, o.frame + k, frames);
        stats = host.render_frame(t0 + k * dt, o.frame + k);
        if (k == from) {
            glFinish();
            times.mark("first frame (GPU drained)");
        }
        const auto image = host.read_resource(host.output_resource());
        if (k == from) times.mark("read back");
        image::write_image(file, image);
        if (k == from) {
            times.mark("image written");
            times.print();
        }
        std::printf("rendered %s (%ux%u, %s) on %s\n", file.c_str(), image.width, image.height,
                    host.output_resource().c_str(), s.context->renderer().c_str());
        for (const auto &f : stats.failures)
            std::fprintf(stderr, "atoll render: %s rendered without pass '%s' (--keep-going): %s\n", file.c_str(),
                         f.pass.c_str(), f.message.c_str());
    }
    const double total = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (rendered > 1) std::printf("the last frame's passes:\n");
    print_timings(stats);
    std::printf("cold start to %swritten image: %.1f ms\n", rendered > 1 ? "the last " : "", total);
    return 0;
}

int cmd_plugins(const Options &o) {
    plugin::SearchOptions search;
    search.explicit_dirs = o.plugin_dirs;
    const auto dirs = plugin::search_dirs(search);
    std::printf("search folders:\n");
    for (const auto &d : dirs) std::printf("  %s\n", d.string().c_str());
    std::printf("%-26s %-9s %-4s %-18s %s\n", "id", "version", "ABI", "name", "file");
    for (const auto &file : plugin::list_libraries(dirs)) {
        const auto r = plugin::probe_isolated(file);
        if (r.ok)
            std::printf("%-26s %-9s %-4u %-18s %s\n", r.description.id.c_str(), r.description.version().c_str(),
                        r.description.abi_version, r.description.name.c_str(), file.string().c_str());
        else std::printf("%-26s refused: %s\n", file.filename().string().c_str(), r.error.c_str());
    }
    return 0;
}

int cmd_check_plugin(const Options &o) {
    const auto r = plugin::probe_isolated(o.file);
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
                std::filesystem::absolute(o.file).string().c_str(), d.id.c_str(), d.name.c_str(), d.version().c_str(),
                d.abi_version, ATOLL_ABI_VERSION_MIN, ATOLL_ABI_VERSION, join(d.depends).c_str(),
                join(d.provides).c_str(), d.description.c_str());
    // What it declares needs its init, so only a plugin that negotiated in the child is loaded
    // here, on a headless context, with its dependencies from the search folders.
    const auto context = gl::create_headless_context();
    host::HostOptions options;
    options.search.explicit_dirs = o.plugin_dirs;
    options.search.explicit_dirs.push_back(std::filesystem::absolute(o.file).parent_path());
    host::Engine host(options);
    host.load_plugins(o.with_plugins);
    host.load_plugins(d.depends);
    try {
        host.load_file(o.file);
    } catch (const plugin::LoadError &e) {
        // Programs built in the plugin's init fail it: with --shaders that is the answer.
        if (!o.check_shaders) throw;
        std::printf("shaders:     FAILED at load\n%s\n", e.what());
        return 1;
    }
    auto print_params = [](const std::vector<const params::ParamDecl *> &list, const char *indent) {
        for (const auto *p : list) {
            char range[64] = "";
            if (p->has_range()) std::snprintf(range, sizeof range, " in [%g, %g]", p->min, p->max);
            const std::string def = p->type == ATOLL_PARAM_STRING ? "\"" + p->default_string + "\""
                                                                  : params::to_string(*p, p->default_value);
            std::printf("%s%-24s %-9s default %s%s%s%s\n", indent, p->name.c_str(), params::type_name(p->type),
                        def.c_str(), range, p->description.empty() ? "" : ": ", p->description.c_str());
            if (p->type == ATOLL_PARAM_ENUM) {
                std::string values;
                for (const auto &n : p->enum_names) values += (values.empty() ? "" : ", ") + n;
                std::printf("%s%-24s one of: %s\n", indent, "", values.c_str());
            }
        }
    };
    std::printf("parameters:\n");
    print_params(host.parameters(d.id), "  ");
    const auto kinds = host.entity_kinds(d.id);
    std::printf("entity kinds:%s\n", kinds.empty() ? " none" : "");
    for (const auto *k : kinds) {
        std::printf("  %s (at most %u)%s%s\n", k->name().c_str(), k->max_count(), k->description().empty() ? "" : ": ",
                    k->description().c_str());
        std::vector<const params::ParamDecl *> list;
        for (const auto &p : k->schema().decls()) list.push_back(&p);
        print_params(list, "    ");
    }
    if (!o.check_shaders) return 0;
    // Programs built lazily (a lit variant, a pass's first run) are built by rendering a frame.
    host.settings().width = host.settings().height = 64;
    try {
        host.render_frame(0.0, 0);
    } catch (const std::exception &e) {
        std::printf("shaders:     FAILED in a frame\n%s\n", e.what());
        return 1;
    }
    const std::string errors = host.check_shaders(d.id);
    if (!errors.empty()) {
        std::printf("shaders:     FAILED\n%s", errors.c_str());
        return 1;
    }
    std::printf("shaders:     %zu stage file(s) build\n", host.shader_files(d.id).size());
    return 0;
}

} // namespace atl::cli

// graph: the scene's compiled frame graph as a picture, DOT text or SVG through Graphviz.
#include "commands/commands.hpp"

#include "graph/frame_graph_dot.hpp"
#include "metrics/table.hpp"

#include <cstdio>
#include <fstream>

namespace atl::cli {

int cmd_graph(const Options &o) {
    const std::string ext = std::filesystem::path(o.output).extension().string();
    if (ext != ".dot" && ext != ".svg")
        throw UsageError("-o takes a .dot file (Graphviz text) or an .svg file (drawn by Graphviz's dot), got '" +
                         o.output + "'");
    // Before any rendering, so a machine without Graphviz learns it at once.
    if (ext == ".svg" && !on_path("dot"))
        throw std::runtime_error("writing " + o.output +
                                 " needs Graphviz's 'dot' program, which is not on PATH; "
                                 "install it (Debian: apt-get install graphviz) or write DOT text with -o graph.dot");
    auto s = load_scene(o, o.bench ? PassClock::sync : PassClock::none);
    auto &host = *s.host;
    const double t = o.time.value_or(s.scene.time);
    graph::DotOptions dot;
    if (o.bench) {
        const auto m = measure(host, t, o.frames.value_or(5));
        for (const auto &p : m.passes) dot.pass_ms[p.name] = metrics::spread(p.wall_ms).median;
    } else {
        host.render_frame(t, 0); // compiles the graph
    }
    dot.width = host.settings().width;
    dot.height = host.settings().height;
    dot.outputs = {host.output_resource()};
    dot.title = std::filesystem::path(s.scene.path).filename().string() + ", " + std::to_string(dot.width) + "x" +
                std::to_string(dot.height) +
                (o.bench ? ", median wall ms of " + std::to_string(o.frames.value_or(5)) +
                               " frames, glFinish around each pass, on " + s.context->renderer()
                         : "");
    const std::string text =
        graph::frame_graph_dot(host.pass_infos(), host.resource_infos(), host.compiled_graph(), dot);
    if (ext == ".dot") {
        std::ofstream out(o.output);
        out << text;
        if (!out.flush())
            throw std::runtime_error("cannot write " + o.output + ": check the folder exists and is writable");
    } else {
        const std::string cmd = "dot -Tsvg -o " + shell_quote(o.output);
        FILE *pipe = popen(cmd.c_str(), "w");
        if (!pipe) throw std::runtime_error("cannot run '" + cmd + "'");
        std::fwrite(text.data(), 1, text.size(), pipe);
        const int status = pclose(pipe);
        if (status != 0)
            throw std::runtime_error("'" + cmd + "' failed (status " + std::to_string(status) +
                                     "); write the DOT text with -o graph.dot to see what it was given");
    }
    const auto &g = host.compiled_graph();
    std::printf("wrote %s: %zu passes run, %zu culled, %zu resources live\n", o.output.c_str(), g.order.size(),
                g.culled.size(), g.live_resources.size());
    return 0;
}

} // namespace atl::cli

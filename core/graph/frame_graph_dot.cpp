#include "graph/frame_graph_dot.hpp"

#include <algorithm>
#include <cstdio>
#include <set>

namespace atl::graph {
namespace {

std::string quote(const std::string &s) {
    std::string q = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') q += '\\';
        q += c;
    }
    return q + "\"";
}

// A multi-line label: each line quoted as a DOT string, joined by DOT's \n.
std::string label(const std::vector<std::string> &lines) {
    std::string joined;
    for (size_t k = 0; k < lines.size(); ++k) {
        const auto q = quote(lines[k]);
        joined += (k ? "\\n" : "") + q.substr(1, q.size() - 2);
    }
    return "\"" + joined + "\"";
}

bool contains(const std::vector<std::string> &names, const std::string &name) {
    return std::find(names.begin(), names.end(), name) != names.end();
}

std::vector<std::string> unique(const std::vector<std::string> &names) {
    std::vector<std::string> out;
    for (const auto &n : names)
        if (!contains(out, n)) out.push_back(n);
    return out;
}

std::string size_text(const ResourceInfo &r, const DotOptions &o) {
    if (r.format == ATOLL_FORMAT_BUFFER) return std::to_string(r.width) + " bytes";
    std::string s;
    if (r.width == 0 && (o.width == 0 || o.height == 0)) {
        char scale[32];
        std::snprintf(scale, sizeof scale, "%g", r.scale);
        s = std::string("frame size x ") + scale;
    } else {
        const auto key = texture_key(r, o.width, o.height);
        s = std::to_string(key.width) + "x" + std::to_string(key.height);
    }
    if (r.layers > 0) s += ", " + std::to_string(r.layers) + (r.layers == 1 ? " layer" : " layers");
    if (r.cube) s += ", cube with mips";
    return s;
}

const char *k_grey = "gray60";

} // namespace

std::string format_name(atoll_format format) {
    switch (format) {
    case ATOLL_FORMAT_RGBA16F: return "RGBA16F";
    case ATOLL_FORMAT_RGBA8: return "RGBA8";
    case ATOLL_FORMAT_RGBA32F: return "RGBA32F";
    case ATOLL_FORMAT_R32F: return "R32F";
    case ATOLL_FORMAT_DEPTH32F: return "DEPTH32F";
    case ATOLL_FORMAT_DEPTH24_STENCIL8: return "DEPTH24_STENCIL8";
    case ATOLL_FORMAT_BUFFER: return "buffer";
    default: return "format " + std::to_string(static_cast<int64_t>(format));
    }
}

std::string frame_graph_dot(const std::vector<PassInfo> &passes, const std::vector<ResourceInfo> &resources,
                            const CompiledGraph &graph, const DotOptions &options) {
    std::vector<bool> culled(passes.size());
    for (size_t c : graph.culled)
        if (c < passes.size()) culled[c] = true;
    std::vector<size_t> position(passes.size()); // 1-based place in the execution order
    for (size_t k = 0; k < graph.order.size(); ++k)
        if (graph.order[k].pass < passes.size()) position[graph.order[k].pass] = k + 1;
    std::set<std::string> written;
    for (const auto &p : passes) written.insert(p.writes.begin(), p.writes.end());

    std::string dot = "digraph frame_graph {\n  rankdir=LR;\n  fontname=\"Helvetica\";\n"
                      "  node [fontname=\"Helvetica\", fontsize=10];\n"
                      "  edge [fontname=\"Helvetica\", fontsize=9];\n";
    if (!options.title.empty()) dot += "  labelloc=t;\n  label=" + quote(options.title) + ";\n";

    // Clusters in the order plugins first registered a pass.
    std::vector<std::string> owners;
    for (const auto &p : passes)
        if (!contains(owners, p.owner)) owners.push_back(p.owner);
    for (size_t c = 0; c < owners.size(); ++c) {
        const auto &owner = owners[c];
        dot += "  subgraph cluster_" + std::to_string(c) + " {\n    label=" + quote(owner) +
               ";\n    style=rounded;\n    color=\"gray75\";\n";
        for (size_t i = 0; i < passes.size(); ++i) {
            const auto &p = passes[i];
            if (p.owner != owner) continue;
            std::vector<std::string> lines{culled[i] ? p.name : "#" + std::to_string(position[i]) + " " + p.name};
            if (culled[i]) lines.push_back("culled");
            if (auto t = options.pass_ms.find(p.name); t != options.pass_ms.end() && !culled[i]) {
                char ms[48];
                std::snprintf(ms, sizeof ms, "%.3f ms", t->second);
                lines.push_back(ms);
            }
            dot += "    " + quote("p:" + p.name) + " [shape=box, label=" + label(lines);
            dot += culled[i] ? std::string(", style=\"dashed,filled\", fillcolor=\"gray92\", color=\"") + k_grey +
                                   "\", fontcolor=\"" + k_grey + "\""
                             : std::string(", style=filled, fillcolor=\"lightsteelblue1\"");
            dot += "];\n";
        }
        dot += "  }\n";
    }

    // Resources: every one a pass touches, with what the graph knows of it.
    std::vector<std::string> touched;
    for (const auto &p : passes) {
        for (const auto &r : p.reads)
            if (!contains(touched, r)) touched.push_back(r);
        for (const auto &r : p.optional_reads)
            if (written.count(r) && !contains(touched, r)) touched.push_back(r);
        for (const auto &w : p.writes)
            if (!contains(touched, w)) touched.push_back(w);
    }
    for (const auto &name : touched) {
        auto it =
            std::find_if(resources.begin(), resources.end(), [&](const ResourceInfo &r) { return r.name == name; });
        std::vector<std::string> lines{name};
        if (it != resources.end()) lines.push_back(format_name(it->format) + " " + size_text(*it, options));
        if (it != resources.end() && it->persistent) lines.push_back("persistent");
        dot += "  " + quote("r:" + name) + " [shape=ellipse, label=" + label(lines);
        if (!contains(graph.live_resources, name))
            dot += std::string(", style=dashed, color=\"") + k_grey + "\", fontcolor=\"" + k_grey + "\"";
        if (contains(options.outputs, name)) dot += ", peripheries=2";
        dot += "];\n";
    }

    // Edges: resource -> pass for a read, pass -> resource for a write (both for a modification).
    for (size_t i = 0; i < passes.size(); ++i) {
        const auto &p = passes[i];
        const std::string id = quote("p:" + p.name);
        const std::string grey = culled[i] ? std::string(" [color=\"") + k_grey + "\"]" : "";
        for (const auto &r : unique(p.reads)) dot += "  " + quote("r:" + r) + " -> " + id + grey + ";\n";
        for (const auto &r : unique(p.optional_reads))
            if (written.count(r) && !contains(p.reads, r))
                dot += "  " + quote("r:" + r) + " -> " + id + " [style=dotted" +
                       (culled[i] ? std::string(", color=\"") + k_grey + "\"" : "") + "];\n";
        for (const auto &w : unique(p.writes)) dot += "  " + id + " -> " + quote("r:" + w) + grey + ";\n";
    }
    return dot + "}\n";
}

} // namespace atl::graph

// The compiled frame graph as a Graphviz DOT picture: passes grouped by plugin, resources with
// format and size, read and write edges, culled passes greyed out, optional per-pass times.
#pragma once

#include "graph/frame_graph.hpp"

#include <map>
#include <string>
#include <vector>

namespace atl::graph {

struct DotOptions {
    std::string title;                     // the graph's caption; "" for none
    uint32_t width = 0, height = 0;        // the frame's size, for resources sized from it
    std::vector<std::string> outputs;      // what the frame shows: drawn with a double border
    std::map<std::string, double> pass_ms; // per pass name; passes without an entry show no time
};

// `graph` is compile()'s answer for `passes` and `resources`. Each plugin (PassInfo::owner) is a
// cluster captioned with its id; a live pass shows its place in the execution order, a culled
// one and what only culled passes touch are grey and dashed. An optional read is an edge
// (dotted) exactly when compile() counts it: when some pass writes the resource.
std::string frame_graph_dot(const std::vector<PassInfo> &passes, const std::vector<ResourceInfo> &resources,
                            const CompiledGraph &graph, const DotOptions &options = {});

// "RGBA16F", "DEPTH32F", "buffer"...: the format as a picture or a message names it.
std::string format_name(atoll_format format);

} // namespace atl::graph

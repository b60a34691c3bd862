// Resource names that resolve or fail: a pass that names a resource no loaded plugin declares
// and that is not well known has most likely misspelt it (`shadows.maps`), and as an optional
// read it would otherwise be silently absent.
#pragma once

#include "graph/frame_graph.hpp"

#include <set>
#include <string>
#include <vector>

namespace atl::graph {

// Names that mean something without a declaration in the loaded set: the host's canvas and
// output chain, and the resources the SDK's contracts publish (atoll/lighting.hpp,
// atoll/tessellation.hpp, atoll/environment.hpp), which are absent when their plugin is not loaded.
inline constexpr const char *k_well_known_resources[] = {
    "scene.color",      "scene.depth", "post.color",          "display.color",          "lights.data",
    "lights.clusters",  "shadow.maps", "tessellation.policy", "environment.irradiance", "environment.specular",
    "environment.brdf",
};

struct UnknownName {
    std::string pass, owner, name;
    const char *use = "";             // "reads", "writes" or "optionally reads"
    std::vector<std::string> nearest; // declared or well-known names a few edits away
    bool optional = false;            // an optional read: absent rather than an error unless strict
    // "pass 'p' of plugin 'o' optionally reads 'shadows.maps', which no loaded plugin declares
    //  and is not a well-known resource; did you mean 'shadow.maps'?"
    std::string message() const;
};

// Every name a pass uses that is neither in `declared` nor well known, in pass order.
std::vector<UnknownName> unknown_names(const std::vector<PassInfo> &passes, const std::set<std::string> &declared);

} // namespace atl::graph

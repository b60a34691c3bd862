// The GL state contract between the host and passes (docs/writing-a-plugin.md, "GL state"):
// the host sets a known baseline before the frame's first pass, and every pass and drawable
// leaves the state below as it found it. The host snapshots it around each call into plugin
// drawing code and fails the one that leaked, naming what it changed.
#pragma once

#include <array>
#include <string>

namespace atl::host {

struct GlState {
    // Capabilities, in the order of k_capabilities in gl_state.cpp.
    std::array<bool, 8> enabled{};
    bool depth_mask = true;
    std::array<bool, 4> color_mask{};
    int depth_func = 0, cull_face = 0, front_face = 0;
    std::array<int, 4> blend_func{};     // src rgb, dst rgb, src alpha, dst alpha
    std::array<int, 2> blend_equation{}; // rgb, alpha
    std::array<int, 2> polygon_mode{};   // front, back
    float polygon_offset_factor = 0, polygon_offset_units = 0;
    int program = 0, vertex_array = 0, active_texture = 0;

    static GlState capture();
};

// Sets the baseline every frame starts from: OpenGL's defaults for the state above (no depth
// test, blend, culling, scissor, stencil or polygon offset; program and vertex array 0; texture
// unit 0). The polygon mode is set by the host before each pass (RenderSettings::wireframe,
// ATOLL_PASS_GEOMETRY).
void apply_baseline_state();

// "" when equal; otherwise each difference as "GL_BLEND enabled (found disabled)", joined.
std::string describe_changes(const GlState &before, const GlState &after);

// Whether the host checks: on unless ATOLL_CHECK_GL_STATE=0 (a handful of glGet calls a pass).
bool gl_state_checks_enabled();

} // namespace atl::host

#version 450 core
// ATOLL_TESS_SPACING is the policy's partition mode (atl::tessellation::defines).
#include "surface.glsl"

layout(quads, ATOLL_TESS_SPACING, ccw) in;

in vec2 tc_grid[];
uniform mat4 u_view_projection;
out vec3 v_world;
out vec3 v_normal;

void main() {
    // Corner 0 holds the patch's whole-number origin; adding gl_TessCoord (exactly 0 or 1 on
    // an edge) gives the neighbour's coordinate bit for bit.
    vec2 g = tc_grid[0] + gl_TessCoord.xy;
    v_world = surface_position(g);
    v_normal = surface_normal(g);
    gl_Position = u_view_projection * vec4(v_world, 1.0);
}

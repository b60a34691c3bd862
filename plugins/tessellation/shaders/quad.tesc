#version 450 core
// Factors from the tessellation policy (atoll/tessellation.glsl): each outer level from its
// edge's two corners only, so neighbours agree; inside levels from the patch. A patch outside
// the drawing camera's view is culled (outer levels 0) when u_cull is set.
#include "atoll/common.glsl"
#include "atoll/tessellation.glsl"
#include "atoll/tessellation_block.glsl"
#include "surface.glsl"

layout(vertices = 4) out;

in vec2 v_grid[];
in vec3 v_world[];
out vec2 tc_grid[];

uniform mat4 u_view_projection; // the camera drawing now (culling only)
uniform bool u_cull;
uniform float u_curvature; // of the displaced surface, at most (deviation metric)

void main() {
    tc_grid[gl_InvocationID] = v_grid[gl_InvocationID];
    if (gl_InvocationID != 0) {
        return;
    }
    vec3 lo = min(min(v_world[0], v_world[1]), min(v_world[2], v_world[3])) - vec3(0.0, abs(u_bump.x), 0.0);
    vec3 hi = max(max(v_world[0], v_world[1]), max(v_world[2], v_world[3])) + vec3(0.0, abs(u_bump.x), 0.0);
    if (u_cull && atoll_tess_outside_frustum(u_view_projection, lo, hi)) {
        gl_TessLevelOuter[0] = 0.0;
        gl_TessLevelOuter[1] = 0.0;
        gl_TessLevelOuter[2] = 0.0;
        gl_TessLevelOuter[3] = 0.0;
        gl_TessLevelInner[0] = 0.0;
        gl_TessLevelInner[1] = 0.0;
        return;
    }
    // Quad domain: outer 0 is the edge u = 0 (corners 0, 3), 1 is v = 0 (0, 1), 2 is u = 1
    // (1, 2), 3 is v = 1 (3, 2); inner 0 runs along u, inner 1 along v.
    float e0 = atoll_tess_surface_edge_level(atoll_tess_policy, v_world[0], v_world[3], u_curvature);
    float e1 = atoll_tess_surface_edge_level(atoll_tess_policy, v_world[0], v_world[1], u_curvature);
    float e2 = atoll_tess_surface_edge_level(atoll_tess_policy, v_world[1], v_world[2], u_curvature);
    float e3 = atoll_tess_surface_edge_level(atoll_tess_policy, v_world[3], v_world[2], u_curvature);
    vec3 center = surface_position(0.5 * (v_grid[0] + v_grid[2]));
    gl_TessLevelOuter[0] = e0;
    gl_TessLevelOuter[1] = e1;
    gl_TessLevelOuter[2] = e2;
    gl_TessLevelOuter[3] = e3;
    gl_TessLevelInner[0] = atoll_tess_inside_level(atoll_tess_policy, center, e1, e3);
    gl_TessLevelInner[1] = atoll_tess_inside_level(atoll_tess_policy, center, e0, e2);
}

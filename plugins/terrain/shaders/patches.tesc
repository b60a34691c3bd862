#version 450 core
// Factors from the tessellation plugin's policy (the SDK's atoll/tessellation.glsl): each outer
// level from its edge's two corners only, so neighbouring patches agree and nothing cracks; the
// inside levels from the patch. Patches whose box (their corners' x and z, the heights they can
// show) lies outside the drawing camera's view get level 0: culled. A flat patch (one height
// over it and its normals' reach: one plane, one normal) is one quad inside, and an edge
// between two flat patches, or of one at the border, one segment: the same surface.
#include "atoll/common.glsl"
#include "atoll/tessellation.glsl"
#include "atoll/tessellation_block.glsl"
#ifdef TERRAIN_MORPH
#include "morph.glsl"
#endif

layout(vertices = 4) out;

in vec2 v_grid[];
in vec3 v_corner[];
out vec2 tc_grid[];
#ifdef TERRAIN_MORPH
// Geomorphing (morph.glsl): the levels are powers of two, and each edge and inside direction
// carries how far it has morphed towards the next coarser level.
patch out vec4 tc_morph_outer;
patch out vec2 tc_morph_inner;
uniform float u_morph_region;
#endif

uniform mat4 u_view_projection; // the camera drawing now: the view, or a light's in a shadow map
uniform float u_height_scale;
uniform int u_patches;
uniform bool u_flat_patches;
// Per patch: the lowest and highest height fraction it can show (patch_range in heightmap.hpp).
layout(binding = 2) uniform sampler2D u_patch_bounds;

bool flat_patch(ivec2 p) {
    vec2 r = texelFetch(u_patch_bounds, p, 0).rg;
    return r.x == r.y;
}

// An edge towards the patch at `p`: flat where that patch is too, or where none is.
bool flat_edge(ivec2 p) {
    return any(lessThan(p, ivec2(0))) || any(greaterThanEqual(p, ivec2(u_patches))) || flat_patch(p);
}

void main() {
    tc_grid[gl_InvocationID] = v_grid[gl_InvocationID];
    if (gl_InvocationID != 0) {
        return;
    }
    ivec2 cell = ivec2(v_grid[0]);
    vec2 fractions = texelFetch(u_patch_bounds, cell, 0).rg;
    vec2 range = fractions * u_height_scale;
    bool flat_self = fractions.x == fractions.y; // as flat_patch tells its neighbours, whatever the scale
    vec3 lo = min(min(v_corner[0], v_corner[1]), min(v_corner[2], v_corner[3]));
    vec3 hi = max(max(v_corner[0], v_corner[1]), max(v_corner[2], v_corner[3]));
    lo.y = min(range.x, range.y);
    hi.y = max(range.x, range.y);
    if (atoll_tess_outside_frustum(u_view_projection, lo, hi)) {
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
    float e0 = atoll_tess_edge_level(atoll_tess_policy, v_corner[0], v_corner[3]);
    float e1 = atoll_tess_edge_level(atoll_tess_policy, v_corner[0], v_corner[1]);
    float e2 = atoll_tess_edge_level(atoll_tess_policy, v_corner[1], v_corner[2]);
    float e3 = atoll_tess_edge_level(atoll_tess_policy, v_corner[3], v_corner[2]);
    vec3 center = 0.25 * (v_corner[0] + v_corner[1] + v_corner[2] + v_corner[3]);
    float i0 = atoll_tess_inside_level(atoll_tess_policy, center, e1, e3);
    float i1 = atoll_tess_inside_level(atoll_tess_policy, center, e0, e2);
#ifdef TERRAIN_MORPH
    float top = atoll_tess_policy.levels.y;
    tc_morph_outer = vec4(terrain_morph_factor(e0, u_morph_region, top), terrain_morph_factor(e1, u_morph_region, top),
                          terrain_morph_factor(e2, u_morph_region, top), terrain_morph_factor(e3, u_morph_region, top));
    tc_morph_inner = vec2(terrain_morph_factor(i0, u_morph_region, top), terrain_morph_factor(i1, u_morph_region, top));
    e0 = terrain_morph_level(e0, top);
    e1 = terrain_morph_level(e1, top);
    e2 = terrain_morph_level(e2, top);
    e3 = terrain_morph_level(e3, top);
    i0 = terrain_morph_level(i0, top);
    i1 = terrain_morph_level(i1, top);
#endif
    if (u_flat_patches && flat_self) {
        i0 = 1.0;
        i1 = 1.0;
        // Quad domain order as above: u = 0 faces the patch at x - 1, v = 0 the one at z - 1.
        bvec4 flat_edges = bvec4(flat_edge(cell - ivec2(1, 0)), flat_edge(cell - ivec2(0, 1)),
                                 flat_edge(cell + ivec2(1, 0)), flat_edge(cell + ivec2(0, 1)));
        e0 = flat_edges.x ? 1.0 : e0;
        e1 = flat_edges.y ? 1.0 : e1;
        e2 = flat_edges.z ? 1.0 : e2;
        e3 = flat_edges.w ? 1.0 : e3;
#ifdef TERRAIN_MORPH
        // A single segment has nothing to morph (its ends are the patch's corners).
        tc_morph_outer = mix(tc_morph_outer, vec4(0.0), flat_edges);
        tc_morph_inner = vec2(0.0);
#endif
    }
    gl_TessLevelOuter[0] = e0;
    gl_TessLevelOuter[1] = e1;
    gl_TessLevelOuter[2] = e2;
    gl_TessLevelOuter[3] = e3;
    gl_TessLevelInner[0] = i0;
    gl_TessLevelInner[1] = i1;
}

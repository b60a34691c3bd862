#version 450 core
// Displacement in the evaluation stage: each generated vertex samples the heightmap and the
// normals baked from it (not the coarse mesh's), with terrain.vert's outputs, so terrain.frag
// shades both variants. ATOLL_TESS_SPACING is the policy's partition mode.
layout(quads, ATOLL_TESS_SPACING, ccw) in;
#ifdef TERRAIN_MORPH
#include "morph.glsl"
patch in vec4 tc_morph_outer;
patch in vec2 tc_morph_inner;
#endif

layout(binding = 0) uniform sampler2D u_heights;
layout(binding = 1) uniform sampler2D u_normals;
uniform mat4 u_view_projection;
uniform int u_patches;
uniform float u_world_size;
uniform float u_height_scale;

in vec2 tc_grid[];
out vec3 v_normal;
out float v_height01;
out vec3 v_world;
out vec2 v_uv;

void main() {
    // Corner 0 holds the patch's whole-number origin; gl_TessCoord is exactly 0 or 1 on an edge.
    vec2 c = gl_TessCoord.xy;
#ifdef TERRAIN_MORPH
    // A vertex on an edge morphs by that edge's level alone, so the patch beside it moves it
    // the same way; inside, each direction by its inside level. Outer 0 is the edge u = 0,
    // 1 is v = 0, 2 is u = 1, 3 is v = 1 (patches.tesc).
    if (c.y == 0.0) {
        c.x = terrain_morph_coord(c.x, gl_TessLevelOuter[1], tc_morph_outer[1]);
    } else if (c.y == 1.0) {
        c.x = terrain_morph_coord(c.x, gl_TessLevelOuter[3], tc_morph_outer[3]);
    } else if (c.x == 0.0) {
        c.y = terrain_morph_coord(c.y, gl_TessLevelOuter[0], tc_morph_outer[0]);
    } else if (c.x == 1.0) {
        c.y = terrain_morph_coord(c.y, gl_TessLevelOuter[2], tc_morph_outer[2]);
    } else {
        c = vec2(terrain_morph_inside_coord(c.x, gl_TessLevelInner[0], tc_morph_inner[0]),
                 terrain_morph_inside_coord(c.y, gl_TessLevelInner[1], tc_morph_inner[1]));
    }
#endif
    vec2 uv = (tc_grid[0] + c) / float(u_patches);
    vec2 n = vec2(textureSize(u_heights, 0));
    vec2 t = (uv * (n - 1.0) + 0.5) / n;
    // Level 0 explicitly: no derivatives outside the fragment stage.
    float h01 = textureLod(u_heights, t, 0.0).r;
    v_height01 = h01;
    v_normal = textureLod(u_normals, t, 0.0).xyz;
    v_uv = uv;
    v_world = vec3((uv.x - 0.5) * u_world_size, h01 * u_height_scale, (uv.y - 0.5) * u_world_size);
    gl_Position = u_view_projection * vec4(v_world, 1.0);
}

#version 450 core
// The corners of a grid of u_patches x u_patches quad patches, from gl_VertexID (no vertex
// buffer): patch p = id / 4, corner id % 4 counter-clockwise from (0, 0). Corners carry whole
// patch-grid coordinates, so the evaluation stage derives every position from integers plus
// gl_TessCoord and two patches meeting at an edge evaluate it to the same bits.
#include "surface.glsl"

out vec2 v_grid;
out vec3 v_world;

void main() {
    int patch_index = gl_VertexID / 4;
    int corner = gl_VertexID % 4;
    ivec2 c = ivec2(corner == 1 || corner == 2 ? 1 : 0, corner >= 2 ? 1 : 0);
    v_grid = vec2(patch_index % u_patches, patch_index / u_patches) + vec2(c);
    v_world = surface_position(v_grid);
    gl_Position = vec4(v_world, 1.0);
}

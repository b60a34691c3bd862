#version 450 core
// A grid of u_grid x u_grid vertices made from gl_VertexID (no vertex buffer), displaced by the
// heightmap. Grid corners land on the heightmap's corner texel centres, so a grid as fine as
// the heightmap puts one vertex on each texel.
layout(binding = 0) uniform sampler2D u_heights;
layout(binding = 1) uniform sampler2D u_normals;
uniform mat4 u_view_projection;
uniform int u_grid;
uniform float u_world_size;
uniform float u_height_scale;
// Plan view (the terrain.normals pass): the grid fills the viewport seen from straight above,
// row 0 at the top, whatever the camera and the heights, so every setting of a sweep covers
// the same pixels with the same (u, w).
uniform bool u_plan;

out vec3 v_normal;
out float v_height01;
out vec3 v_world;
out vec2 v_uv;

void main() {
    int i = gl_VertexID % u_grid;
    int j = gl_VertexID / u_grid;
    vec2 uv = vec2(i, j) / float(max(u_grid - 1, 1));
    vec2 n = vec2(textureSize(u_heights, 0));
    vec2 t = (uv * (n - 1.0) + 0.5) / n;
    float h01 = texture(u_heights, t).r;
    v_height01 = h01;
    v_normal = texture(u_normals, t).xyz;
    v_uv = uv;
    v_world = vec3((uv.x - 0.5) * u_world_size, h01 * u_height_scale, (uv.y - 0.5) * u_world_size);
    gl_Position = u_plan ? vec4(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.0, 1.0)
                         : u_view_projection * vec4(v_world, 1.0);
}

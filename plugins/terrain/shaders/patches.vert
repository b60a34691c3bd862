#version 450 core
// The tessellated variant's coarse mesh: u_patches x u_patches quad patches made from
// gl_VertexID (no vertex buffer), patch p = id / 4, corner id % 4 counter-clockwise from
// (0, 0), each corner displaced by the heightmap so the control stage measures the surface.
// Corners carry whole patch-grid coordinates: two patches evaluate a shared edge to the same bits.
layout(binding = 0) uniform sampler2D u_heights;
uniform int u_patches;
uniform float u_world_size;
uniform float u_height_scale;

out vec2 v_grid;
out vec3 v_corner;

void main() {
    int patch_index = gl_VertexID / 4;
    int corner = gl_VertexID % 4;
    v_grid = vec2(patch_index % u_patches, patch_index / u_patches) +
             vec2(corner == 1 || corner == 2 ? 1.0 : 0.0, corner >= 2 ? 1.0 : 0.0);
    vec2 uv = v_grid / float(u_patches);
    vec2 n = vec2(textureSize(u_heights, 0));
    float h01 = texture(u_heights, (uv * (n - 1.0) + 0.5) / n).r;
    v_corner = vec3((uv.x - 0.5) * u_world_size, h01 * u_height_scale, (uv.y - 0.5) * u_world_size);
    gl_Position = vec4(v_corner, 1.0);
}

#version 450 core
// Bakes the normal of every heightmap texel with the shared height-field functions, once per
// change of heightmap, height scale, world size or method (not per frame).
#include "atoll/common.glsl"
#include "atoll/heightfield.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D u_heights; // normalised [0, 1], texel (0, 0) = top-left
layout(binding = 0, rgba32f) writeonly uniform image2D u_normals;
uniform float u_height_scale;
uniform vec2 u_spacing; // world size of one texel step in x and z
uniform int u_method;
uniform float u_world_size; // for HEIGHTFIELD_ANALYTIC

float H(int x, int z, ivec2 n) {
    return texelFetch(u_heights, clamp(ivec2(x, z), ivec2(0), n - 1), 0).r * u_height_scale;
}

void main() {
    ivec2 n = textureSize(u_heights, 0);
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (p.x >= n.x || p.y >= n.y) {
        return;
    }
    int x = p.x;
    int z = p.y;
    vec3 normal;
    if (u_method == HEIGHTFIELD_ANALYTIC) {
        vec2 uv = vec2(p) / vec2(max(n - 1, ivec2(1)));
        normal = heightfield_analytic_normal(uv, u_world_size, u_height_scale);
    } else if (u_method == HEIGHTFIELD_CROSS_PRODUCTS) {
        normal = heightfield_normal_cross_products(H(x, z, n), H(x - 1, z, n), H(x + 1, z, n), H(x, z - 1, n),
                                                   H(x, z + 1, n), max(u_spacing.x, 1e-30f), max(u_spacing.y, 1e-30f));
    } else {
        float sx = heightfield_slope(H(x - 2, z, n), H(x - 1, z, n), H(x, z, n), H(x + 1, z, n), H(x + 2, z, n),
                                     x, n.x, u_spacing.x, u_method);
        float sz = heightfield_slope(H(x, z - 2, n), H(x, z - 1, n), H(x, z, n), H(x, z + 1, n), H(x, z + 2, n),
                                     z, n.y, u_spacing.y, u_method);
        normal = heightfield_normal(sx, sz);
    }
    imageStore(u_normals, p, vec4(normal, 0.0f));
}

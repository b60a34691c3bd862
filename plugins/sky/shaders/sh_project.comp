#version 450 core
// Projects the radiance cube's level 0 onto 9 SH coefficients: each invocation sums a strided
// share of the texels weighted by their exact solid angle, then the group adds the shares.
// Writes the coefficients after the block's header of "environment.irradiance".
#include "atoll/common.glsl"
#include "atoll/environment.glsl"

layout(local_size_x = 64) in;
layout(binding = 0) uniform samplerCube u_radiance; // with a nearest sampler
uniform int u_size;

layout(std430, binding = 0) buffer Environment {
    uvec4 info;
    vec4 sh[9];
} u_out;

shared vec3 s_partial[64][9];

void main() {
    uint id = gl_LocalInvocationID.x;
    vec3 acc[9];
    for (int i = 0; i < 9; ++i) acc[i] = vec3(0.0);
    int texels = 6 * u_size * u_size;
    for (int k = int(id); k < texels; k += 64) {
        int face = k / (u_size * u_size);
        int xy = k - face * u_size * u_size;
        int y = xy / u_size;
        int x = xy - y * u_size;
        vec3 d = cube_texel_direction(face, x, y, u_size);
        vec3 c = textureLod(u_radiance, d, 0.0).rgb * cube_texel_solid_angle(x, y, u_size);
        for (int i = 0; i < 9; ++i) acc[i] += c * sh_basis(i, d);
    }
    for (int i = 0; i < 9; ++i) s_partial[id][i] = acc[i];
    barrier();
    for (uint stride = 32u; stride > 0u; stride >>= 1u) {
        if (id < stride)
            for (int i = 0; i < 9; ++i) s_partial[id][i] += s_partial[id + stride][i];
        barrier();
    }
    if (id < 9u) u_out.sh[id] = vec4(s_partial[0][id], 0.0);
}

#version 450 core
// One face of one level of "environment.specular": the radiance cube convolved with GGX for
// the level's roughness, with n = v = r (Karis 2013), importance-sampled; each sample reads
// the radiance cube's mip whose texel covers the sample's solid angle (filtered importance
// sampling, Krivanek and Colbert 2008), so few samples give little noise.
#include "atoll/common.glsl"
#include "atoll/environment.glsl"
#include "prefilter_math.glsl"

layout(binding = 0) uniform samplerCube u_radiance;
uniform int u_face;
uniform float u_size;        // this level's width
uniform float u_source_size; // the radiance cube's level 0 width
uniform float u_roughness;
uniform uint u_samples;

layout(location = 0) out vec4 o_color;

void main() {
    vec2 st = gl_FragCoord.xy / u_size * 2.0 - 1.0;
    vec3 n = normalize(cube_direction(u_face, st.x, st.y));
    float alpha = u_roughness * u_roughness;
    if (alpha < 1e-4) {
        o_color = vec4(textureLod(u_radiance, n, 0.0).rgb, 1.0);
        return;
    }
    vec3 up = abs(n.y) < 0.999 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
    vec3 tx = normalize(cross(up, n));
    vec3 ty = cross(n, tx);
    float texel = 4.0 * ATOLL_PI / (6.0 * u_source_size * u_source_size);
    vec3 sum = vec3(0.0);
    float weight = 0.0;
    for (uint i = 0u; i < u_samples; ++i) {
        vec2 xi = vec2((float(i) + 0.5) / float(u_samples), radical_inverse(i));
        vec3 hl = ggx_half_vector(xi, alpha);
        vec3 h = tx * hl.x + ty * hl.y + n * hl.z;
        vec3 l = 2.0 * dot(n, h) * h - n;
        float n_dot_l = dot(n, l);
        if (n_dot_l > 0.0) {
            // pdf of l = D(h) n.h / (4 v.h) = D / 4 with n = v.
            float pdf = ggx_distribution(hl.z, alpha) * 0.25;
            float lod = 0.5 * log2(1.0 / (float(u_samples) * pdf * texel)) + 1.0;
            sum += textureLod(u_radiance, l, max(lod, 0.0)).rgb * n_dot_l;
            weight += n_dot_l;
        }
    }
    o_color = vec4(sum / max(weight, 1e-30), 1.0);
}

#version 450 core
// CPU-vs-GPU agreement test: the shared lighting functions on the GPU, over lights read through
// the same std430 struct the lighting plugin uploads (a layout mismatch shows as disagreement).
#include "atoll/common.glsl"
#include "atoll/lighting.glsl"
layout(local_size_x = 64) in;
struct Sample { vec4 position; vec4 normal; vec4 view; };
layout(std430, binding = 0) readonly buffer Lights { AtollLight lights[]; };
layout(std430, binding = 1) readonly buffer Samples { Sample samples[]; };
layout(std430, binding = 2) writeonly buffer Results { vec4 results[]; };
uniform uint u_count;
uniform uint u_lights;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= u_count) return;
    Sample s = samples[i];
    AtollLight l = lights[i % u_lights];
    vec3 c = light_contribution(l, s.position.xyz, s.normal.xyz, s.view.xyz, vec3(0.7f, 0.5f, 0.3f), s.view.w);
    results[3u * i] = vec4(c, light_attenuation(s.position.w, l.attenuation.xyz));
    results[3u * i + 1u] = l.shadow_matrix * vec4(s.position.xyz, 1.0f);
    vec2 bp = blinn_phong(s.normal.xyz, vec3(light_vector(l, s.position.xyz)), s.view.xyz, s.normal.w);
    results[3u * i + 2u] = vec4(bp, spot_factor(s.position.xyz - l.position_type.xyz, l.direction_range.xyz,
                                                l.cone_shadow.x, l.cone_shadow.y), 0.0f);
}

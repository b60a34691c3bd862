#version 450 core
// "environment.brdf": the split sum's (A, B), n.v across and roughness up, with texel centres
// at both ends (texel i of n stands for i / (n - 1)).
#include "atoll/common.glsl"
#include "atoll/environment.glsl"
#include "prefilter_math.glsl"

uniform vec2 u_size;
uniform uint u_samples;

layout(location = 0) out vec4 o_color;

void main() {
    vec2 at = (gl_FragCoord.xy - 0.5) / (u_size - 1.0);
    o_color = vec4(split_sum_dfg(at.x, at.y, u_samples), 0.0, 1.0);
}

#version 450 core
// The lit shaders' PCF (atoll_shadow_pcf in atoll/lights_block.glsl) at given points, for both
// layers of the map array, so the test can hold its compare gathers against a CPU loop of bilinear compare taps.
#define ATOLL_LIGHTS 1
#define ATOLL_SHADOWS 1
#include "atoll/common.glsl"
#include "atoll/lighting.glsl"
#include "atoll/lights_block.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Points { vec4 points[]; };
layout(std430, binding = 1) writeonly buffer Results { vec4 results[]; };
uniform uint u_count;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= u_count) return;
    vec3 w = points[i].xyz;
    vec3 up = vec3(0.0, 1.0, 0.0);
    results[i] = vec4(atoll_shadow_pcf(atoll_lights[0], w, up), atoll_shadow_pcf(atoll_lights[1], w, up), 0.0, 0.0);
}

#version 450 core
#include "atoll/common.glsl"

uniform vec3 u_color;
uniform float u_rings;
uniform int u_invert;
uniform vec2 u_viewport;
out vec4 o_color;

void main() {
    // Distance from the centre in units of the half short side: 1 at the nearest edge.
    vec2 p = (gl_FragCoord.xy - 0.5 * u_viewport) / (0.5 * min(u_viewport.x, u_viewport.y));
    float ring = saturate(0.5 + 0.5 * cos(6.28318530718 * u_rings * length(p)));
    if (u_invert != 0) ring = 1.0 - ring;
    o_color = vec4(u_color * ring, 1.0);
}

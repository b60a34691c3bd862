#version 450 core
#include "atoll/common.glsl"
#include "tonemap.glsl"

// post.color when a post effect wrote it, else scene.color: the HDR image, one texel per pixel.
layout(binding = 0) uniform sampler2D u_hdr;
uniform float u_ev;
uniform int u_curve;

layout(location = 0) out vec4 o_color;

// What a display can show of values the curves are not defined for: NaN is black (a NaN
// pixel has no colour to keep, and black cannot spread through later filtering), +Inf the
// largest half (the curves map it to white), negative values and -Inf zero light.
float sanitize(float x) {
    if (isnan(x) || x <= 0.0) return 0.0;
    return isinf(x) ? 65504.0 : min(x, 65504.0);
}

void main() {
    vec3 c = texelFetch(u_hdr, ivec2(gl_FragCoord.xy), 0).rgb;
    c = vec3(sanitize(c.r), sanitize(c.g), sanitize(c.b));
    o_color = vec4(tonemap_display(c, u_ev, u_curve), 1.0);
}

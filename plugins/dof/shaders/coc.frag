#version 450 core
// Each pixel's linear depth and blur sigma, once, for the blur passes' taps: without it every
// tap of both passes linearised its depth and evaluated the circle of confusion again, half of
// the blur's time on llvmpipe. Half precision is enough for both: sigma to 0.05 %, and depth for
// the mask's 2 % comparison (beyond 65504 m it is +Inf, which still compares as farther).
#include "dof_common.glsl"

layout(location = 0) out vec4 o_coc;

void main() {
    float d = depth_at(ivec2(gl_FragCoord.xy));
    float z = dof_linear_depth(d, u_near, u_far);
    o_coc = vec4(z, pixel_sigma(d, z, focus_point_depth()), 0.0, 1.0);
}

#version 450 core
// Half resolution's inputs, once per half-res texel: the colour, the mean of the 2x2 full-res
// pixels under the texel (what a bilinear fetch at their shared corner returned), with the
// linear depth in its alpha, and the linear depth and sigma of the pixel above and right of
// that corner, the one a tap at the corner reads (blur.frag, coc_at of the floored full-res
// position). The blur passes then fetch texels of quarter-size images instead of filtering the
// full-res colour and reading a full-res coc.
#include "dof_common.glsl"

layout(binding = 0) uniform sampler2D u_source; // scene.color

layout(location = 0) out vec4 o_color; // dof.half_color
layout(location = 1) out vec4 o_coc;   // dof.half_coc: linear depth, sigma (as coc.frag)

void main() {
    ivec2 last = textureSize(u_source, 0) - 1;
    ivec2 lo = min(2 * ivec2(gl_FragCoord.xy), last); // the edge texel repeats, as clamp-to-edge does
    ivec2 hi = min(lo + 1, last);
    vec4 bottom = 0.5 * (texelFetch(u_source, lo, 0) + texelFetch(u_source, ivec2(hi.x, lo.y), 0));
    vec4 top = 0.5 * (texelFetch(u_source, ivec2(lo.x, hi.y), 0) + texelFetch(u_source, hi, 0));
    float d = depth_at(hi);
    float z = dof_linear_depth(d, u_near, u_far);
    // The colour's alpha carries the depth too (no pass reads the blur's alpha): the thin lens's
    // discrete taps read a tap's depth and blur from the one fetch of its colour.
    o_color = vec4(0.5 * (bottom.rgb + top.rgb), z);
    o_coc = vec4(z, pixel_sigma(d, z, focus_point_depth()), 0.0, 1.0);
}

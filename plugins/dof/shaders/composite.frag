#version 450 core
// Sharp and blurred images blended by each pixel's own blur (the reference scene's t, or the thin lens's
// sigma), into post.color. A pixel of zero blur is the sharp pixel, bit for bit; a pixel whose
// sharp value is not finite takes the blur of its finite neighbours (black without one), so
// no NaN leaves the pass.
#include "dof_common.glsl"

layout(binding = 0) uniform sampler2D u_sharp; // scene.color
layout(binding = 2) uniform sampler2D u_blur;  // dof.blur or dof.half (upsampled bilinearly)
uniform bool u_has_blur;
uniform float u_full_sigma; // the smallest sigma the blur image shows: below it, a blend

layout(location = 0) out vec4 o_color;

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec4 sharp = texelFetch(u_sharp, p, 0);
    vec4 blur = vec4(0.0, 0.0, 0.0, 1.0);
    float t = 0.0;
    if (u_has_blur) {
        blur = textureLod(u_blur, gl_FragCoord.xy / vec2(textureSize(u_sharp, 0)), 0.0);
        float d = depth_at(p);
        float z = dof_linear_depth(d, u_near, u_far);
        float sigma = pixel_sigma(d, z, 0.0);
        // Below the blur's own cut-off (dof_radius) a pixel is sharp, at either resolution.
        t = DOF_MODE == 0 ? dof_seed_blend(focus_point_depth(), d, u_blend_scale)
                        : (dof_radius(sigma) == 0 ? 0.0 : saturate(sigma / u_full_sigma));
    }
    if (!finite4(sharp)) {
        o_color = finite4(blur) ? vec4(blur.rgb, 1.0) : vec4(0.0, 0.0, 0.0, 1.0);
    } else if (t > 0.0) {
        o_color = vec4(sharp.rgb + (blur.rgb - sharp.rgb) * t, sharp.a); // exact where blur == sharp
    } else {
        o_color = sharp;
    }
}

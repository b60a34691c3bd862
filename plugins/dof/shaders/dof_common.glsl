// What the blur and composite passes share: the parameters of the lens and each pixel's blur.
#include "atoll/common.glsl"
#include "dof.glsl"

layout(binding = 1) uniform sampler2D u_depth; // scene.depth, full resolution
// DOF_MODE, compiled in: 0 depth_blend, 1 thin_lens (dof.cpp, program()).
uniform float u_sigma;         // depth_blend: the blur's sigma; thin_lens: the largest; full-res pixels
uniform vec2 u_focus_uv;       // depth_blend: where the focus depth is sampled (GL uv, v = 1 at the top)
uniform float u_blend_scale;
uniform float u_focus;         // thin_lens: focus distance, metres
uniform float u_aperture;
uniform float u_focal;
uniform float u_tan_half_fov;
uniform float u_height;        // output height, pixels
uniform float u_near;
uniform float u_far;

float depth_at(ivec2 p) {
    ivec2 size = textureSize(u_depth, 0);
    return texelFetch(u_depth, clamp(p, ivec2(0), size - 1), 0).r;
}

float focus_point_depth() {
    ivec2 size = textureSize(u_depth, 0);
    return depth_at(ivec2(u_focus_uv * vec2(size)));
}

// The blur of a pixel of window depth d (linear distance z), as a Gaussian sigma in full-res
// pixels: the reference scene's blend times its sigma, or the thin lens's circle of confusion.
float pixel_sigma(float d, float z, float focus_depth) {
    if (DOF_MODE == 0) {
        return dof_seed_blend(focus_depth, d, u_blend_scale) * u_sigma;
    }
    float coc = dof_coc_pixels(z, u_focus, u_aperture, u_focal, u_tan_half_fov, u_height, 4.0 * u_sigma);
    return min(dof_sigma_of_coc(coc), u_sigma);
}

bool finite4(vec4 c) {
    return !any(isnan(c)) && !any(isinf(c));
}

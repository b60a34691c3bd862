#version 450 core
// One direction of the separable Gaussian, gathered per pixel: weights from sigma, normalised
// by the sum of the weights used, radius about 3 sigma (at most DOF_MAX_TAPS a side; wider, a
// stride). Taps that are not finite, and sharp taps in front of the centre (dof_tap_mask), are
// left out, so NaN does not spread and a sharp foreground does not bleed over the blurred
// background.
#include "dof_common.glsl"

// DOF_HALF_INPUTS (resolution half): the source and the coc are half-res images
// (half_prepare.frag), else scene.color (or the first pass's result) and dof.coc at full size.
// DOF_DEPTH_IN_ALPHA (half inputs, thin lens, discrete taps): the source's alpha is each texel's
// linear depth, and a tap's sigma follows from it, so a tap is one fetch instead of two (the
// coc's); the output's alpha passes the centre's depth on to the second pass.
layout(binding = 0) uniform sampler2D u_source;
layout(binding = 3) uniform sampler2D u_coc;    // linear depth, sigma
uniform vec2 u_direction;   // (1, 0) or (0, 1)
uniform float u_dst_scale;  // destination (and source) pixels per full-res pixel: 1 or 0.5
uniform bool u_bilinear;    // pairs of taps merged into one linear fetch

layout(location = 0) out vec4 o_color;

// The sum is kept relative to the first finite tap, so a constant neighbourhood sums to exactly
// zero and comes out as its own value, bit for bit, whatever the weights' rounding.
vec4 g_base = vec4(0.0);
vec4 g_sum = vec4(0.0);
float g_weight = 0.0;
float g_centre_z;

// At full-res pixel p.
vec2 coc_at(ivec2 p) {
    ivec2 size = textureSize(u_coc, 0);
#ifdef DOF_HALF_INPUTS
    p >>= 1; // texel p / 2 holds pixel (p / 2) * 2 + 1, which is p itself for the taps' odd p
#endif
    return texelFetch(u_coc, clamp(p, ivec2(0), size - 1), 0).xy;
}

// Whether the tap `offset` destination pixels from the centre may add to it (dof_tap_mask).
float mask_at(vec2 centre, float offset) {
    vec2 p = centre + u_direction * (offset / u_dst_scale); // full-res pixels
    vec2 tap = coc_at(ivec2(floor(p)));
    return dof_tap_mask(g_centre_z, tap.x, tap.y, abs(offset) / u_dst_scale);
}

// Adds the fetched tap `c` with weight `w` (> 0), unless it is not finite.
void accumulate(vec4 c, float w) {
    if (!finite4(c)) {
        return;
    }
    if (g_weight == 0.0) {
        g_base = c;
    }
    g_sum += (c - g_base) * w;
    g_weight += w;
}

// Adds the source at `offset` destination pixels from the centre with weight `w`, unless it is
// not finite: a texel when `on_texel` (a whole offset, in a source of the destination's size),
// else a linear fetch.
void add(vec2 centre, float offset, float w, bool on_texel) {
    if (w <= 0.0) {
        return;
    }
    vec2 p = centre + u_direction * (offset / u_dst_scale);
    ivec2 size = textureSize(u_source, 0);
    vec4 c = on_texel ? texelFetch(u_source, clamp(ivec2(floor(p * u_dst_scale)), ivec2(0), size - 1), 0)
                      : textureLod(u_source, p * u_dst_scale / vec2(size), 0.0);
    accumulate(c, w);
}

#ifdef DOF_DEPTH_IN_ALPHA
// The tap `offset` destination pixels from the centre, a texel of the source, masked by its own
// depth and blur (dof_tap_mask) and weighted by `w`, unless it is not finite.
void add_tap(vec2 centre, float offset, float w) {
    ivec2 size = textureSize(u_source, 0);
    vec4 c = texelFetch(u_source, clamp(ivec2(floor(centre * u_dst_scale)) + ivec2(u_direction * offset), ivec2(0), size - 1), 0);
    w *= dof_tap_mask(g_centre_z, c.a, pixel_sigma(0.0, c.a, 0.0), abs(offset) / u_dst_scale);
    if (w > 0.0) {
        accumulate(c, w);
    }
}

void main() {
    vec2 centre = gl_FragCoord.xy / u_dst_scale;
    vec4 own = texelFetch(u_source, ivec2(gl_FragCoord.xy), 0);
    g_centre_z = own.a;
    float sigma = pixel_sigma(0.0, own.a, 0.0) * u_dst_scale;
    int radius = dof_radius(sigma);
    int stride = max(1, (radius + DOF_MAX_TAPS - 1) / DOF_MAX_TAPS);
    add_tap(centre, 0.0, 1.0);
    for (int k = stride; k <= radius; k += stride) {
        float w = dof_weight(float(k), sigma);
        add_tap(centre, float(k), w);
        add_tap(centre, -float(k), w);
    }
    o_color = vec4(g_weight > 0.0 ? g_base.rgb + g_sum.rgb / g_weight : vec3(0.0), own.a);
}
#else
void main() {
    vec2 centre = gl_FragCoord.xy / u_dst_scale;
    vec2 own = coc_at(ivec2(floor(centre)));
    g_centre_z = own.x;
    // The depth blend blurs everything by one sigma and blends afterwards; the thin lens blurs each
    // pixel by its own circle of confusion.
    float sigma = (DOF_MODE == 0 ? u_sigma : own.y) * u_dst_scale;
    int radius = dof_radius(sigma);
    int stride = max(1, (radius + DOF_MAX_TAPS - 1) / DOF_MAX_TAPS);
    add(centre, 0.0, 1.0, true);
    if (u_bilinear && stride == 1) {
        // Taps k and k + 1 as one linear fetch between them, weighted by their sum (Rákos
        // 2010), where the mask keeps both; where it drops one, the pair is fetched apart, so
        // the mask stays exact at depth edges.
        for (int k = 1; k <= radius; k += 2) {
            float a = dof_weight(float(k), sigma);
            float b = k + 1 <= radius ? dof_weight(float(k + 1), sigma) : 0.0;
            for (int side = -1; side <= 1; side += 2) {
                float s = float(side);
                float ma = mask_at(centre, s * float(k)), mb = mask_at(centre, s * float(k + 1));
                if (ma == 1.0 && mb == 1.0) {
                    add(centre, s * (float(k) + b / (a + b)), a + b, false);
                } else {
                    add(centre, s * float(k), a * ma, true);
                    add(centre, s * float(k + 1), b * mb, true);
                }
            }
        }
    } else {
        for (int k = stride; k <= radius; k += stride) {
            float w = dof_weight(float(k), sigma);
            add(centre, float(k), w * mask_at(centre, float(k)), true);
            add(centre, -float(k), w * mask_at(centre, -float(k)), true);
        }
    }
    o_color = g_weight > 0.0 ? g_base + g_sum / g_weight : vec4(0.0, 0.0, 0.0, 1.0);
}
#endif

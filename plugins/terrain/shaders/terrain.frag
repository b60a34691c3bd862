#version 450 core
#include "atoll/common.glsl"
#include "atoll/heightfield.glsl"

layout(binding = 0) uniform sampler2D u_heights;
in vec3 v_normal;
in float v_height01;
in vec3 v_world;
in vec2 v_uv;
uniform float u_world_size;
uniform float u_height_scale;
uniform int u_method;       // HEIGHTFIELD_*
// The surface (G-buffer) variant writes what resolve.frag shades: world position and height
// fraction, and the unit normal with 1 marking covered pixels.
layout(location = 0) out vec4 o_color;
#ifndef TERRAIN_NORMALS_OUTPUT
layout(location = 1) out vec4 o_normal;
#endif

// World height at continuous texel position s (texel centres at whole numbers), bilinear and
// clamped to the edge texels like the bake's texelFetch.
float height_at(vec2 s, vec2 n) {
    return texture(u_heights, (clamp(s, vec2(0.0f), n - 1.0f) + 0.5f) / n).r * u_height_scale;
}

// The bake's formulas (normals.comp) at this fragment's own position instead of at texels:
// neighbours one and two texels away, the border rule within a texel of an edge.
vec3 fragment_normal(vec2 uv) {
    if (u_method == HEIGHTFIELD_ANALYTIC) {
        return heightfield_analytic_normal(uv, u_world_size, u_height_scale);
    }
    ivec2 size = textureSize(u_heights, 0);
    vec2 n = vec2(size);
    vec2 s = uv * (n - 1.0f);
    vec2 spacing = vec2(size.x > 1 ? u_world_size / (n.x - 1.0f) : 0.0f,
                        size.y > 1 ? u_world_size / (n.y - 1.0f) : 0.0f);
    vec2 ex = vec2(1.0f, 0.0f);
    vec2 ez = vec2(0.0f, 1.0f);
    if (u_method == HEIGHTFIELD_CROSS_PRODUCTS) {
        if (!(spacing.x > 0.0f) && !(spacing.y > 0.0f)) {
            return vec3(0.0f, 1.0f, 0.0f);
        }
        return heightfield_normal_cross_products(height_at(s, n), height_at(s - ex, n), height_at(s + ex, n),
                                       height_at(s - ez, n), height_at(s + ez, n), max(spacing.x, 1e-30f),
                                       max(spacing.y, 1e-30f));
    }
    float sx = heightfield_slope(height_at(s - 2.0f * ex, n), height_at(s - ex, n), height_at(s, n),
                                 height_at(s + ex, n), height_at(s + 2.0f * ex, n),
                                 heightfield_rule_index(s.x, size.x), size.x, spacing.x, u_method);
    float sz = heightfield_slope(height_at(s - 2.0f * ez, n), height_at(s - ez, n), height_at(s, n),
                                 height_at(s + ez, n), height_at(s + 2.0f * ez, n),
                                 heightfield_rule_index(s.y, size.y), size.y, spacing.y, u_method);
    return heightfield_normal(sx, sz);
}

void main() {
    // The stage is a compile-time variant, not a uniform: llvmpipe runs both sides of a
    // uniform branch, and the fragment normal's ten fetches doubled the vertex stage's frame.
#ifdef TERRAIN_FRAGMENT_NORMALS
    vec3 n = safe_normalize(fragment_normal(v_uv), vec3(0.0f, 1.0f, 0.0f));
#else
    vec3 n = safe_normalize(v_normal, vec3(0.0f, 1.0f, 0.0f));
#endif
#ifdef TERRAIN_NORMALS_OUTPUT
    // Alpha 0.5 marks the border band (within a texel of an edge, where the border rules
    // apply), 1 the interior; the sweep's angle metric reports them apart.
    vec2 s = v_uv * (vec2(textureSize(u_heights, 0)) - 1.0f);
    float limit = float(textureSize(u_heights, 0).x) - 2.0f;
    float limit_z = float(textureSize(u_heights, 0).y) - 2.0f;
    bool border = s.x < 1.0f || s.y < 1.0f || s.x > limit || s.y > limit_z;
    o_color = vec4(n, border ? 0.5f : 1.0f);
#else
    o_color = vec4(v_world, v_height01);
    o_normal = vec4(n, 1.0);
#endif
}

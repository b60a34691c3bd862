// Atoll shared lighting math: attenuation, spot cone, Blinn-Phong, shadow-map depth compare, and
// one light's whole contribution. Dual-compiled as GLSL and as C++ (plugins/lighting/
// lighting_math.hpp), following the subset rules at the top of common.glsl, so CPU tests call
// the exact code the GPU runs. Every function returns finite values for any finite input,
// including the degenerate ones the reference scene's formulas break on (see each comment).
#ifndef ATOLL_LIGHTING_GLSL
#define ATOLL_LIGHTING_GLSL

// Needs atoll/common.glsl included first (like heightfield.glsl), so C++ can include both.

// Light types, stored as a float in AtollLight.position_type.w (the reference scene used position.w too).
const float ATOLL_LIGHT_DIRECTIONAL = 0.0f;
const float ATOLL_LIGHT_POINT = 1.0f;
const float ATOLL_LIGHT_SPOT = 2.0f;

// The largest factor attenuation may give: with colour * intensity <= 64 the product stays far
// below RGBA16F's 65504, so a light touching a surface cannot write Inf.
const float ATOLL_MAX_ATTENUATION = 64.0f;

// One light as the std430 buffer "lights.data" holds it (160 bytes, all members 16-aligned so
// C++ and std430 agree; plugins/lighting/lights_layout.hpp checks the offsets).
struct AtollLight {
    vec4 position_type;    // xyz world position (point, spot); w type
    vec4 direction_range;  // xyz direction the light travels (directional, spot); w range (0 = unlimited)
    vec4 color_intensity;  // linear rgb, intensity
    vec4 attenuation;      // constant, linear, quadratic, specular strength
    vec4 cone_shadow;      // cos(inner), cos(outer), layer of its shadow map (-1 none), shininess
    vec4 shadow_params;    // constant bias (depth units), normal offset (world), PCF radius (texels), 1
    mat4 shadow_matrix;    // world -> shadow map [0,1]^3 (after the divide by w)
};

// 1 / (c + l d + q d^2), the reference scene's falloff. All coefficients 0 means "no falloff" (1), not
// 1/0; a light on the surface (d = 0) with c = 0 is capped at ATOLL_MAX_ATTENUATION instead of
// Inf. Negative or NaN inputs count as 0.
ATOLL_FN float light_attenuation(float d, vec3 clq)
{
    float c = clq.x > 0.0f ? clq.x : 0.0f;
    float l = clq.y > 0.0f ? clq.y : 0.0f;
    float q = clq.z > 0.0f ? clq.z : 0.0f;
    float dd = d > 0.0f ? min(d, 1e18f) : 0.0f;
    if (c + l + q == 0.0f) {
        return 1.0f;
    }
    float denom = c + l * dd + q * dd * dd;
    return denom > 1.0f / ATOLL_MAX_ATTENUATION ? 1.0f / denom : ATOLL_MAX_ATTENUATION;
}

// Window that takes a light's falloff to exactly 0 at its range, so the light can be left out of
// every cluster its sphere does not touch: (1 - (d/r)^4)^2 (Karis 2013, as in Filament), 1 at the
// light and flat near it, so short of the range the reference scene's falloff is kept. Range 0 or less, or
// NaN, is "unlimited" (1 everywhere), the reference scene's behaviour.
ATOLL_FN float range_window(float d, float range)
{
    if (!(range > 0.0f)) {
        return 1.0f;
    }
    float x = d / range;
    float x2 = x * x;
    float w = saturate(1.0f - x2 * x2);
    return w * w;
}

// Smooth spot falloff from 1 inside the inner cone to 0 outside the outer one. The cones are
// given as cosines of their half-angles: 0 degrees (cos 1) lights only the exact axis, 180
// (cos -1) lights every direction. Equal cones give a hard edge instead of smoothstep's 0/0.
ATOLL_FN float spot_factor(vec3 light_to_point, vec3 spot_direction, float cos_inner, float cos_outer)
{
    vec3 a = safe_normalize(spot_direction, vec3(0.0f, -1.0f, 0.0f));
    vec3 d = safe_normalize(light_to_point, a);
    float c = dot(a, d);
    float outer = clamp(cos_outer, -1.0f, 1.0f);
    float inner = clamp(max(cos_inner, outer), -1.0f, 1.0f);
    if (inner - outer < 1e-6f) {
        // A few ulp of slack: normalize() leaves dot(a, a) at 1 - 1e-7 on some GPUs, which
        // would make a 0-degree cone dark even on its axis.
        return c >= outer - 1e-6f ? 1.0f : 0.0f;
    }
    return smoothstep(outer, inner, c);
}

// Blinn-Phong: x = Lambert diffuse, y = specular. Zero normal, zero light or view direction and
// view opposite to the light (half vector 0) fall back to defined directions; shininess 0 gives
// a constant lobe of 1 on the lit side (pow(0, 0) is undefined in GLSL), 1e4 a needle that
// underflows to 0 off-peak. No specular on the unlit side.
ATOLL_FN vec2 blinn_phong(vec3 normal, vec3 to_light, vec3 to_view, float shininess)
{
    vec3 n = safe_normalize(normal, vec3(0.0f, 1.0f, 0.0f));
    vec3 l = safe_normalize(to_light, n);
    vec3 v = safe_normalize(to_view, n);
    float ndotl = dot(n, l);
    if (!(ndotl > 0.0f)) {
        return vec2(0.0f, 0.0f);
    }
    vec3 h = safe_normalize(l + v, n);
    float ndoth = dot(n, h);
    float s = shininess > 0.0f ? min(shininess, 1e6f) : 0.0f;
    float spec = ndoth > 0.0f ? (s == 0.0f ? 1.0f : pow(min(ndoth, 1.0f), s)) : 0.0f;
    return vec2(ndotl, spec);
}

// 1 where the receiver at depth `receiver` (after biasing) is nearer the light than the stored
// occluder depth, else 0: what one hardware GL_COMPARE_REF_TO_TEXTURE tap (GL_LEQUAL) returns.
ATOLL_FN float shadow_compare(float receiver, float stored, float bias)
{
    return receiver - bias <= stored ? 1.0f : 0.0f;
}

// Receiver position moved along the normal by `offset` world units, more at grazing light
// (where acne is worst), none when the light is straight above.
ATOLL_FN vec3 shadow_offset_position(vec3 world, vec3 normal, vec3 to_light, float offset)
{
    vec3 n = safe_normalize(normal, vec3(0.0f, 1.0f, 0.0f));
    vec3 l = safe_normalize(to_light, n);
    float grazing = 1.0f - saturate(dot(n, l));
    return world + n * (offset * grazing);
}

// Light direction towards the light and distance for any light type (distance 0 for
// directional). A zero directional vector means "straight down" rather than NaN.
ATOLL_FN vec4 light_vector(AtollLight light, vec3 world)
{
    if (light.position_type.w == ATOLL_LIGHT_DIRECTIONAL) {
        return vec4(-safe_normalize(vec3(light.direction_range), vec3(0.0f, -1.0f, 0.0f)), 0.0f);
    }
    vec3 d = vec3(light.position_type) - world;
    float dist = length(d);
    return vec4(safe_normalize(d, vec3(0.0f, 1.0f, 0.0f)), dist);
}

// How a light arrives at `world`, before shadows: xyz the unit direction towards it, w the
// factor of its colour * intensity that arrives (falloff, range window, spot cone; 1 for a
// directional light). Smooth in `world`, so a surface may compute it per vertex and interpolate.
ATOLL_FN vec4 light_incidence(AtollLight light, vec3 world)
{
    vec4 lv = light_vector(light, world);
    float k = 1.0f;
    if (light.position_type.w != ATOLL_LIGHT_DIRECTIONAL) {
        k = light_attenuation(lv.w, vec3(light.attenuation)) * range_window(lv.w, light.direction_range.w);
    }
    if (light.position_type.w == ATOLL_LIGHT_SPOT) {
        k *= spot_factor(-vec3(lv), vec3(light.direction_range), light.cone_shadow.x, light.cone_shadow.y);
    }
    return vec4(vec3(lv), k);
}

// One light's reflected radiance at `world`, `shadow` in [0, 1] already looked up.
ATOLL_FN vec3 light_contribution(AtollLight light, vec3 world, vec3 normal, vec3 to_view, vec3 albedo,
                                 float shadow)
{
    vec4 incidence = light_incidence(light, world);
    vec2 bp = blinn_phong(normal, vec3(incidence), to_view, light.cone_shadow.w);
    vec3 radiance = vec3(light.color_intensity) * light.color_intensity.w * (incidence.w * shadow);
    return radiance * (albedo * bp.x + vec3(light.attenuation.w * bp.y));
}

// The cluster of a view-aligned grid (dims.xyz tiles across, tiles up, depth slices) that holds
// a point at clip-space position `clip`, `depth` along the view axis: tiles split NDC evenly,
// slices split [near, far] geometrically, slice s starting at near * (far / near)^(s / dims.z)
// (`slicing` = near, dims.z / log2(far / near)). Points outside the grid clamp to its border
// cells; NaN lands in cell 0. Returns x + dims.x * (y + dims.y * z). The lighting plugin assigns
// lights to cells on the CPU with this same function's boundaries.
ATOLL_FN int cluster_index(vec4 clip, float depth, vec4 dims, vec4 slicing)
{
    float w = clip.w > 1e-30f ? clip.w : 1e-30f;
    float fx = floor((clip.x / w * 0.5f + 0.5f) * dims.x);
    float fy = floor((clip.y / w * 0.5f + 0.5f) * dims.y);
    float fz = depth > slicing.x ? floor(log2(depth / slicing.x) * slicing.y) : 0.0f;
    int x = fx >= 0.0f ? int(min(fx, dims.x - 1.0f)) : 0;
    int y = fy >= 0.0f ? int(min(fy, dims.y - 1.0f)) : 0;
    int z = fz >= 0.0f ? int(min(fz, dims.z - 1.0f)) : 0;
    return x + int(dims.x) * (y + int(dims.y) * z);
}

#endif // ATOLL_LIGHTING_GLSL

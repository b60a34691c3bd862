// The lighting plugin's light list and shadow maps as a geometry plugin's lit shader sees them.
// GLSL only (it declares a buffer and samplers). Include after atoll/common.glsl and
// atoll/lighting.glsl. Compiled in only under the defines a geometry plugin sets when the
// resources exist: ATOLL_LIGHTS (buffer "lights.data" bound at ATOLL_LIGHTS_BINDING) and
// ATOLL_SHADOWS (textures "shadow.dir0"/"shadow.dir1" at units ATOLL_SHADOW_UNIT0/1, with a
// GL_COMPARE_REF_TO_TEXTURE sampler). Numbers mirror plugins/lighting/lights_layout.hpp.
#ifndef ATOLL_LIGHTS_BLOCK_GLSL
#define ATOLL_LIGHTS_BLOCK_GLSL

#ifdef ATOLL_LIGHTS
#define ATOLL_LIGHTS_BINDING 3
#define ATOLL_SHADOW_UNIT0 6
#define ATOLL_SHADOW_UNIT1 7

layout(std430, binding = ATOLL_LIGHTS_BINDING) readonly buffer AtollLights {
    uvec4 atoll_light_header;  // x count, y shadow count, z/w: 1 + slot of the light of map 0/1 (0 none)
    vec4 atoll_ambient;        // rgb ambient light, w unused
    AtollLight atoll_lights[];
};

#ifdef ATOLL_SHADOWS
layout(binding = ATOLL_SHADOW_UNIT0) uniform sampler2DShadow atoll_shadow_map0;
layout(binding = ATOLL_SHADOW_UNIT1) uniform sampler2DShadow atoll_shadow_map1;

// PCF over one map: the average of (2r+1)^2 bilinear compare taps one texel apart, computed
// from the (2r+2)^2 texels they touch with (r+1)^2 compare gathers. Per axis the taps' bilinear
// weights sum to (1-f, 1, ..., 1, f) over those texels, so this equals the tap loop up to
// rounding, at a quarter of the fetches for r = 1. The sampler is a parameter, and each caller
// passes a fixed one, because llvmpipe runs both sides of every branch: choosing the map per tap
// (`index == 0 ? map0 : map1`) sampled both maps for every tap of every light.
// Outside the map's volume the receiver counts as lit. Gathers are clamped a texel inside the
// used viewport of the map, which is smaller than the texture when the map size is below the
// maximum (the texels beyond it are never cleared).
float atoll_shadow_pcf(sampler2DShadow map, AtollLight light, vec3 world, vec3 normal)
{
    vec3 to_light = vec3(light_vector(light, world));
    vec3 p = shadow_offset_position(world, normal, to_light, light.shadow_params.y);
    vec4 s = light.shadow_matrix * vec4(p, 1.0);
    vec3 c = s.xyz / (abs(s.w) > 1e-30 ? s.w : 1.0);
    float scale = light.shadow_params.w;
    if (!(c.x >= 0.0 && c.y >= 0.0 && c.x <= scale && c.y <= scale && c.z <= 1.0)) return 1.0;
    vec2 size = vec2(textureSize(map, 0));
    int r = int(light.shadow_params.z);
    float ref = saturate(c.z - light.shadow_params.x);
    vec2 t = c.xy * size - 0.5;   // texel space of the bilinear footprint: texels i0, i0 + 1
    vec2 i0 = floor(t);
    vec2 f = t - i0;
    vec2 lo = vec2(1.0), hi = vec2(scale) * size - 1.0; // gather corners inside the used viewport
    float sum = 0.0;
    for (int y = 0; y <= r; ++y) {
        float wy0 = y == 0 ? 1.0 - f.y : 1.0;
        float wy1 = y == r ? f.y : 1.0;
        for (int x = 0; x <= r; ++x) {
            float wx0 = x == 0 ? 1.0 - f.x : 1.0;
            float wx1 = x == r ? f.x : 1.0;
            // The corner shared by texels (i0 - r + 2x, i0 - r + 2y) .. (+1, +1).
            vec2 corner = clamp(i0 - float(r) + 2.0 * vec2(x, y) + 1.0, lo, hi);
            vec4 g = textureGather(map, corner / size, ref); // (0,1) (1,1) (1,0) (0,0)
            sum += (g.w * wx0 + g.z * wx1) * wy0 + (g.x * wx0 + g.y * wx1) * wy1;
        }
    }
    return sum / float((2 * r + 1) * (2 * r + 1));
}
#endif

// Ambient plus every light of the list, with shadows where compiled in. Each shadow map is
// looked up once, before the loop, for the light the header names (not inside the loop, where
// llvmpipe's masked execution would pay the lookup for every light, shadowed or not).
vec3 atoll_shade(vec3 world, vec3 normal, vec3 to_view, vec3 albedo)
{
    vec3 color = albedo * atoll_ambient.rgb;
    uint count = atoll_light_header.x;
    float shadow0 = 1.0, shadow1 = 1.0;
    uint slot0 = atoll_light_header.z, slot1 = atoll_light_header.w;
#ifdef ATOLL_SHADOWS
    // max(., 1) - 1: slot 0 stands in when a map is absent, so the read stays in bounds.
    if (slot0 != 0u) shadow0 = atoll_shadow_pcf(atoll_shadow_map0, atoll_lights[max(slot0, 1u) - 1u], world, normal);
    if (slot1 != 0u) shadow1 = atoll_shadow_pcf(atoll_shadow_map1, atoll_lights[max(slot1, 1u) - 1u], world, normal);
#endif
    for (uint i = 0u; i < count; ++i) {
        float shadow = i + 1u == slot0 ? shadow0 : (i + 1u == slot1 ? shadow1 : 1.0);
        color += light_contribution(atoll_lights[i], world, normal, to_view, albedo, shadow);
    }
    return color;
}
#endif // ATOLL_LIGHTS

#endif // ATOLL_LIGHTS_BLOCK_GLSL

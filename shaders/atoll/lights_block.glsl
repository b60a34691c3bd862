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
    uvec4 atoll_light_header;  // x count, y shadow count
    vec4 atoll_ambient;        // rgb ambient light, w unused
    AtollLight atoll_lights[];
};

#ifdef ATOLL_SHADOWS
layout(binding = ATOLL_SHADOW_UNIT0) uniform sampler2DShadow atoll_shadow_map0;
layout(binding = ATOLL_SHADOW_UNIT1) uniform sampler2DShadow atoll_shadow_map1;

// PCF: (2r+1)^2 bilinear compare taps (each already a 2x2 hardware PCF), uniform weights. Outside
// the map's volume the receiver counts as lit. Taps are clamped half a texel inside the used
// viewport of the map, which is smaller than the texture when the map size is below the maximum.
float atoll_shadow_lookup(AtollLight light, vec3 world, vec3 normal)
{
    int index = int(light.cone_shadow.z);
    if (index < 0) return 1.0;
    vec3 to_light = vec3(light_vector(light, world));
    vec3 p = shadow_offset_position(world, normal, to_light, light.shadow_params.y);
    vec4 s = light.shadow_matrix * vec4(p, 1.0);
    vec3 c = s.xyz / (abs(s.w) > 1e-30 ? s.w : 1.0);
    float scale = light.shadow_params.w;
    if (!(c.x >= 0.0 && c.y >= 0.0 && c.x <= scale && c.y <= scale && c.z <= 1.0)) return 1.0;
    vec2 texel = 1.0 / vec2(index == 0 ? textureSize(atoll_shadow_map0, 0) : textureSize(atoll_shadow_map1, 0));
    int r = int(light.shadow_params.z);
    float sum = 0.0;
    float ref = saturate(c.z - light.shadow_params.x);
    for (int y = -r; y <= r; ++y)
        for (int x = -r; x <= r; ++x) {
            vec2 uv = clamp(c.xy + vec2(x, y) * texel, 0.5 * texel, vec2(scale) - 0.5 * texel);
            sum += index == 0 ? texture(atoll_shadow_map0, vec3(uv, ref)) : texture(atoll_shadow_map1, vec3(uv, ref));
        }
    return sum / float((2 * r + 1) * (2 * r + 1));
}
#endif

// Ambient plus every light of the list, with shadows where compiled in.
vec3 atoll_shade(vec3 world, vec3 normal, vec3 to_view, vec3 albedo)
{
    vec3 color = albedo * atoll_ambient.rgb;
    uint count = atoll_light_header.x;
    for (uint i = 0u; i < count; ++i) {
        float shadow = 1.0;
#ifdef ATOLL_SHADOWS
        shadow = atoll_shadow_lookup(atoll_lights[i], world, normal);
#endif
        color += light_contribution(atoll_lights[i], world, normal, to_view, albedo, shadow);
    }
    return color;
}
#endif // ATOLL_LIGHTS

#endif // ATOLL_LIGHTS_BLOCK_GLSL

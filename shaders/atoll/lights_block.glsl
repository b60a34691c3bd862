// The lighting plugin's light list and shadow maps as a geometry plugin's lit shader sees them.
// GLSL only (it declares a buffer and a sampler). Include after atoll/common.glsl and
// atoll/lighting.glsl (it includes atoll/brdf.glsl itself). atoll_shade lights a surface with
// Blinn-Phong, atoll_shade_brdf with the physically based BRDF. Compiled in only under the
// defines a geometry plugin sets when the resources exist: ATOLL_LIGHTS (buffer "lights.data"
// bound at ATOLL_LIGHTS_BINDING) and ATOLL_SHADOWS (the depth array "shadow.maps" at unit ATOLL_SHADOW_UNIT, with a
// GL_COMPARE_REF_TO_TEXTURE sampler) and ATOLL_CLUSTERS (buffer "lights.clusters" at
// ATOLL_CLUSTERS_BINDING). Numbers mirror atoll/lighting.hpp (layout version 3: the lights that
// cast shadows come first, light k on layer k; then those every pixel loops over; then, when
// clustered, the ones only the clusters they reach list).
#ifndef ATOLL_LIGHTS_BLOCK_GLSL
#define ATOLL_LIGHTS_BLOCK_GLSL

#include "atoll/brdf.glsl"

#ifdef ATOLL_LIGHTS
#define ATOLL_LIGHTS_BINDING 3
#define ATOLL_SHADOW_UNIT 6

#ifdef ATOLL_LIGHT_ARRAY
// While the list fits a uniform block (atl::lighting::uniform_capacity): the same bytes as a
// uniform block (std140 lays this struct out as std430 does), which llvmpipe reads once per
// draw where it fetches a storage buffer's lights for every pixel lane. ATOLL_LIGHT_ARRAY is the
// count when specialised, else a capacity of at least the count.
layout(std140, binding = ATOLL_LIGHTS_BINDING) uniform AtollLights {
    uvec4 atoll_light_header;
    vec4 atoll_ambient;
    AtollLight atoll_lights[ATOLL_LIGHT_ARRAY];
};
#else
layout(std430, binding = ATOLL_LIGHTS_BINDING) readonly buffer AtollLights {
    uvec4 atoll_light_header;  // x count, y shadow count (lights 0..y-1 cast, on layers 0..y-1), z layout
                               // version, w lights every pixel loops over (the rest: through clusters)
    vec4 atoll_ambient;        // rgb ambient light, w unused
    AtollLight atoll_lights[];
};
#endif

#ifdef ATOLL_CLUSTERS
#define ATOLL_CLUSTERS_BINDING 5

// Clustered forward shading (Olsson, Billeter and Assarsson 2012), with a bit per light and
// cell instead of index lists, so the buffer's size follows the light count, not the camera.
// Bit i of a cell's words is light atoll_light_header.w + i.
layout(std430, binding = ATOLL_CLUSTERS_BINDING) readonly buffer AtollClusters {
    mat4 atoll_cluster_view_projection; // the camera the cells were built for: world -> clip
    vec4 atoll_cluster_view_depth;      // dot with vec4(world, 1): distance along the view axis
    vec4 atoll_cluster_slicing;         // near, slices / log2(far / near) (see cluster_index)
    uvec4 atoll_cluster_dims;           // tiles across, tiles up, slices, 32-bit words per cell
    uint atoll_cluster_masks[];
};
#endif

#ifdef ATOLL_SHADOWS
layout(binding = ATOLL_SHADOW_UNIT) uniform sampler2DArrayShadow atoll_shadow_maps;

// PCF over one layer: the average of (2r+1)^2 bilinear compare taps one texel apart, computed
// from the (2r+2)^2 texels they touch with (r+1)^2 compare gathers. Per axis the taps' bilinear
// weights sum to (1-f, 1, ..., 1, f) over those texels, so this equals the tap loop up to
// rounding, at a quarter of the fetches for r = 1. Outside the map's volume the receiver
// counts as lit; gathers are clamped a texel inside the map.
float atoll_shadow_pcf(AtollLight light, vec3 world, vec3 normal)
{
    vec3 to_light = vec3(light_vector(light, world));
    vec3 p = shadow_offset_position(world, normal, to_light, light.shadow_params.y);
    vec4 s = light.shadow_matrix * vec4(p, 1.0);
    if (!(s.w > 1e-30)) return 1.0; // behind a spot light's eye
    vec3 c = s.xyz / s.w;
    if (!(c.x >= 0.0 && c.y >= 0.0 && c.x <= 1.0 && c.y <= 1.0 && c.z <= 1.0)) return 1.0;
    vec2 size = vec2(textureSize(atoll_shadow_maps, 0).xy);
    float layer = light.cone_shadow.z;
    int r = int(light.shadow_params.z);
    float ref = saturate(c.z - light.shadow_params.x);
    vec2 t = c.xy * size - 0.5;   // texel space of the bilinear footprint: texels i0, i0 + 1
    vec2 i0 = floor(t);
    vec2 f = t - i0;
    vec2 lo = vec2(1.0), hi = size - 1.0; // gather corners inside the map
    float sum = 0.0;
    for (int y = 0; y <= r; ++y) {
        float wy0 = y == 0 ? 1.0 - f.y : 1.0;
        float wy1 = y == r ? f.y : 1.0;
        for (int x = 0; x <= r; ++x) {
            float wx0 = x == 0 ? 1.0 - f.x : 1.0;
            float wx1 = x == r ? f.x : 1.0;
            // The corner shared by texels (i0 - r + 2x, i0 - r + 2y) .. (+1, +1).
            vec2 corner = clamp(i0 - float(r) + 2.0 * vec2(x, y) + 1.0, lo, hi);
            vec4 g = textureGather(atoll_shadow_maps, vec3(corner / size, layer), ref); // (0,1) (1,1) (1,0) (0,0)
            sum += (g.w * wx0 + g.z * wx1) * wy0 + (g.x * wx0 + g.y * wx1) * wy1;
        }
    }
    return sum / float((2 * r + 1) * (2 * r + 1));
}
#endif

// Which reflection model atoll_shade_lights_ evaluates: lighting.glsl's Blinn-Phong (the
// material's base colour as the albedo) or brdf.glsl's BRDF. Always a constant argument, so the
// compiler keeps only one side.
const int ATOLL_SHADING_BLINN_PHONG = 0;
const int ATOLL_SHADING_BRDF = 1;

vec3 atoll_light_(AtollLight light, vec3 world, vec3 normal, vec3 to_view, AtollMaterial m, int model,
                  float shadow)
{
    if (model == ATOLL_SHADING_BRDF) return brdf_light_contribution(light, world, normal, to_view, m, shadow);
    return light_contribution(light, world, normal, to_view, m.base_color, shadow);
}

// `color` plus every light of the list, with shadows where compiled in. The shadow-casting
// lights come first, so two loops with uniform bounds replace a per-light branch (llvmpipe runs
// both sides of a branch, which would pay the PCF lookups for every light).
vec3 atoll_shade_lights_(vec3 color, vec3 world, vec3 normal, vec3 to_view, AtollMaterial m, int model)
{
#ifdef ATOLL_LIGHT_COUNT
    // Specialised for the scene's counts (atl::lighting::defines): one call per light at a
    // constant index, which NIR does not unroll from a loop (the body is over its size limit):
    // a constant index is one load per draw on llvmpipe, a loop counter one per pixel lane.
#ifdef ATOLL_SHADOWS
#define ATOLL_SHADE_SHADOWED_(i) \
    color += atoll_light_(atoll_lights[i], world, normal, to_view, m, model, \
                          atoll_shadow_pcf(atoll_lights[i], world, normal));
    ATOLL_SHADOWED_LIGHTS(ATOLL_SHADE_SHADOWED_)
#undef ATOLL_SHADE_SHADOWED_
#endif
#define ATOLL_SHADE_(i) color += atoll_light_(atoll_lights[i], world, normal, to_view, m, model, 1.0);
    ATOLL_UNSHADOWED_LIGHTS(ATOLL_SHADE_)
#undef ATOLL_SHADE_
#else
#ifdef ATOLL_LIGHT_ARRAY
    uint count = min(atoll_light_header.x, uint(ATOLL_LIGHT_ARRAY));
#else
    uint count = atoll_light_header.x;
#endif
    uint shadowed = min(atoll_light_header.y, count);
#ifdef ATOLL_SHADOWS
    for (uint i = 0u; i < shadowed; ++i)
        color += atoll_light_(atoll_lights[i], world, normal, to_view, m, model,
                              atoll_shadow_pcf(atoll_lights[i], world, normal));
#else
    shadowed = 0u;
#endif
#ifdef ATOLL_CLUSTERS
    uint everywhere = min(atoll_light_header.w, count);
#else
    uint everywhere = count;
#endif
    for (uint i = shadowed; i < everywhere; ++i)
        color += atoll_light_(atoll_lights[i], world, normal, to_view, m, model, 1.0);
#ifdef ATOLL_CLUSTERS
    vec4 dims = vec4(atoll_cluster_dims);
    int cell = cluster_index(atoll_cluster_view_projection * vec4(world, 1.0),
                             dot(atoll_cluster_view_depth, vec4(world, 1.0)), dims, atoll_cluster_slicing);
    uint words = atoll_cluster_dims.w;
    uint first = uint(cell) * words;
    for (uint k = 0u; k < words; ++k) {
        uint bits = atoll_cluster_masks[first + k];
        while (bits != 0u) {
            uint i = everywhere + 32u * k + uint(findLSB(bits));
            bits &= bits - 1u;
            if (i < count)
                color += atoll_light_(atoll_lights[i], world, normal, to_view, m, model, 1.0);
        }
    }
#endif
#endif
    return color;
}

// Ambient plus every light of the list under Blinn-Phong.
vec3 atoll_shade(vec3 world, vec3 normal, vec3 to_view, vec3 albedo)
{
    return atoll_shade_lights_(albedo * atoll_ambient.rgb, world, normal, to_view, atoll_material(albedo, 0.0, 1.0),
                               ATOLL_SHADING_BLINN_PHONG);
}

// The same lights, shadows and clusters under the physically based BRDF (atoll/brdf.glsl): the
// ambient light through brdf_ambient (occlusion applied), the material's emission added.
vec3 atoll_shade_brdf(vec3 world, vec3 normal, vec3 to_view, AtollMaterial m)
{
    vec3 color = brdf_ambient(normal, to_view, m, atoll_ambient.rgb) + m.emissive;
    return atoll_shade_lights_(color, world, normal, to_view, m, ATOLL_SHADING_BRDF);
}

// The lights over light the caller gathered otherwise (the environment's, atoll/environment.glsl,
// and the emission): `base` is added as it is.
vec3 atoll_shade_brdf_over(vec3 base, vec3 world, vec3 normal, vec3 to_view, AtollMaterial m)
{
    return atoll_shade_lights_(base, world, normal, to_view, m, ATOLL_SHADING_BRDF);
}
#endif // ATOLL_LIGHTS

#endif // ATOLL_LIGHTS_BLOCK_GLSL

#version 450 core
// Water over the opaque scene: Fresnel between the sky's reflection (the environment's
// prefiltered cube where the sky publishes one, else a gradient of the water's own) and a body
// colour tinted by the depth of water under it, GGX highlights from every light of the lighting
// plugin (shadowed where it has shadow maps), and a fade of alpha and colour towards the shore,
// where the water above the terrain gets thin. Output is premultiplied: rgb + (1 - a) * background.
#include "atoll/common.glsl"
#include "atoll/lighting.glsl"
#include "atoll/lights_block.glsl"
#include "atoll/environment.glsl"
#include "atoll/environment_block.glsl"
#include "water_math.glsl"
#include "opaque_depth.glsl"

in vec3 v_world;
in vec3 v_normal;
#ifdef WATER_VERTEX_SHADOWS
in float v_shadow[ATOLL_SHADOW_COUNT]; // looked up per vertex (water.vert)
#endif
#ifdef WATER_VERTEX_LIGHTS
in vec4 v_light[ATOLL_LIGHT_COUNT];   // light_incidence per vertex (water.vert)
#endif
layout(binding = 0) uniform sampler2D u_opaque_depth;
uniform vec3 u_eye;
uniform vec2 u_near_far;
uniform vec3 u_shallow_color;
uniform vec3 u_deep_color;
uniform vec3 u_sky_zenith;
uniform vec3 u_sky_horizon;
uniform vec4 u_depths;     // tint depth, clarity (transmittance 1/e), shore fade, Fresnel F0
uniform vec2 u_specular;   // strength, perceptual roughness
uniform vec3 u_to_sun;     // the default sun, without a lighting plugin
uniform vec3 u_sun_color;
uniform vec3 u_ambient;
layout(location = 0) out vec4 o_color;

// Diffuse irradiance and specular radiance summed over the lights.
struct WaterLight { vec3 diffuse; vec3 specular; };

void add_light(inout WaterLight acc, vec3 radiance, vec3 l, vec3 n, vec3 v)
{
    acc.diffuse += radiance * max(dot(n, l), 0.0);
    acc.specular += radiance * (u_specular.x * water_ggx_specular(n, l, v, u_specular.y, u_depths.w));
}

#ifdef ATOLL_LIGHTS
// `incidence`: light_incidence, at this fragment or interpolated from the vertices.
void add_atoll_light(inout WaterLight acc, AtollLight light, vec4 incidence, vec3 n, vec3 v, float shadow)
{
    add_light(acc, vec3(light.color_intensity) * light.color_intensity.w * (incidence.w * shadow), vec3(incidence), n, v);
}
#endif

void main()
{
    float opaque = opaque_depth_at(u_opaque_depth);
    float thickness = opaque_thickness(opaque, u_near_far.x, u_near_far.y);
    vec3 v = safe_normalize(u_eye - v_world, vec3(0.0, 1.0, 0.0));
    vec3 n = safe_normalize(v_normal, vec3(0.0, 1.0, 0.0));
    if (dot(n, v) < 0.0) n = -n; // seen from below (camera under water): shade the side facing it

    WaterLight acc = WaterLight(vec3(0.0), vec3(0.0));
    vec3 ambient;
#ifdef ATOLL_LIGHTS
    ambient = atoll_ambient.rgb;
#ifdef ATOLL_LIGHT_COUNT
    // One call per light at a constant index (atoll_shade in atoll/lights_block.glsl says why).
#ifdef WATER_VERTEX_LIGHTS
#define WATER_INCIDENCE_(i) v_light[i]
#else
#define WATER_INCIDENCE_(i) light_incidence(atoll_lights[i], v_world)
#endif
#ifdef WATER_VERTEX_SHADOWS
#define WATER_SHADOW_(i) saturate(v_shadow[i])
#else
#define WATER_SHADOW_(i) atoll_shadow_pcf(atoll_lights[i], v_world, n)
#endif
#ifdef ATOLL_SHADOWS
#define WATER_SHADOWED_(i) add_atoll_light(acc, atoll_lights[i], WATER_INCIDENCE_(i), n, v, WATER_SHADOW_(i));
    ATOLL_SHADOWED_LIGHTS(WATER_SHADOWED_)
#endif
#define WATER_UNSHADOWED_(i) add_atoll_light(acc, atoll_lights[i], WATER_INCIDENCE_(i), n, v, 1.0);
    ATOLL_UNSHADOWED_LIGHTS(WATER_UNSHADOWED_)
#else
    uint count = atoll_light_header.x;
    uint shadowed = min(atoll_light_header.y, count);
#ifdef ATOLL_SHADOWS
    for (uint i = 0u; i < shadowed; ++i)
        add_atoll_light(acc, atoll_lights[i], light_incidence(atoll_lights[i], v_world), n, v,
                        atoll_shadow_pcf(atoll_lights[i], v_world, n));
#else
    shadowed = 0u;
#endif
    for (uint i = shadowed; i < count; ++i)
        add_atoll_light(acc, atoll_lights[i], light_incidence(atoll_lights[i], v_world), n, v, 1.0);
#endif
#else
    ambient = u_ambient;
    add_light(acc, u_sun_color, safe_normalize(u_to_sun, vec3(0.0, 1.0, 0.0)), n, v);
#endif

    float fresnel = water_fresnel(dot(n, v), u_depths.w);
#ifdef ATOLL_ENVIRONMENT
    vec3 sky = atoll_environment_radiance(reflect(-v, n), u_specular.y);
    ambient = atoll_environment_diffuse(n);
#else
    vec3 sky = sky_gradient(reflect(-v, n), u_sky_horizon, u_sky_zenith, u_sky_horizon, 1.5);
#endif
    vec3 body = mix(u_shallow_color, u_deep_color, 1.0 - exp(-thickness / u_depths.x)) * (ambient + acc.diffuse);
    float transmit = exp(-thickness / u_depths.y); // of the opaque surface seen through the water
    float shore = saturate(thickness / u_depths.z);
    vec3 rgb = (1.0 - fresnel) * (1.0 - transmit) * body + fresnel * sky + acc.specular;
    float alpha = 1.0 - (1.0 - fresnel) * transmit;
    o_color = shore * vec4(rgb, alpha);
}

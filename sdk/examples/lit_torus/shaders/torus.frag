#version 450 core
// Lit by the scene's lighting plugin (ATOLL_LIGHTS, every light and its shadow), else by a sun;
// with TORUS_BRDF through the physically based BRDF, else Blinn-Phong.
#include "atoll/common.glsl"
#include "atoll/lighting.glsl"
#include "atoll/lights_block.glsl"

in vec3 v_world;
in vec3 v_normal;
uniform vec3 u_albedo;
uniform vec3 u_eye;
uniform float u_metallic;
uniform float u_roughness;
layout(location = 0) out vec4 o_color;

void main() {
    vec3 n = safe_normalize(v_normal, vec3(0.0, 1.0, 0.0));
    vec3 to_sun = normalize(vec3(0.45, 0.75, 0.35));
#ifdef TORUS_BRDF
    AtollMaterial m = atoll_material(u_albedo, u_metallic, u_roughness);
#ifdef ATOLL_LIGHTS
    vec3 c = atoll_shade_brdf(v_world, n, u_eye - v_world, m);
#else
    vec3 c = brdf_ambient(n, u_eye - v_world, m, vec3(0.25)) + 0.75 * ATOLL_PI * brdf_evaluate(n, to_sun, u_eye - v_world, m);
#endif
#else
#ifdef ATOLL_LIGHTS
    vec3 c = atoll_shade(v_world, n, u_eye - v_world, u_albedo);
#else
    vec3 c = u_albedo * (0.25 + 0.75 * max(dot(n, to_sun), 0.0));
#endif
#endif
    o_color = vec4(c, 1.0);
}

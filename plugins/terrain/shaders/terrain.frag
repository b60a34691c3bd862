#version 450 core
#include "atoll/common.glsl"
#include "atoll/heightfield.glsl"
#include "atoll/lighting.glsl"
#include "atoll/lights_block.glsl"

in vec3 v_normal;
in float v_height01;
in vec3 v_world;
uniform vec3 u_eye;
uniform vec3 u_to_light; // default sun, when no lighting plugin offers a light list
uniform vec3 u_light_color;
uniform vec3 u_ambient;
uniform float u_sand_level;
uniform float u_blend;
layout(location = 0) out vec4 o_color;

void main() {
    vec3 n = safe_normalize(v_normal, vec3(0.0f, 1.0f, 0.0f));
    vec3 albedo = terrain_albedo(v_height01, 1.0f - n.y, u_sand_level, u_blend);
#ifdef ATOLL_LIGHTS
    o_color = vec4(atoll_shade(v_world, n, u_eye - v_world, albedo), 1.0);
#else
    o_color = vec4(terrain_shade(albedo, n, u_to_light, u_light_color, u_ambient), 1.0);
#endif
}

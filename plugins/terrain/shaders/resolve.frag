#version 450 core
// Deferred shading of the terrain: each covered pixel is lit once, from what the surface pass
// (terrain.frag) wrote. Shading in the surface pass itself ran the lights for every lane of
// llvmpipe's pixel blocks that a small triangle touched, several times the pixels it covers.
#include "atoll/common.glsl"
#include "atoll/heightfield.glsl"
#include "atoll/lighting.glsl"
#include "atoll/lights_block.glsl"

layout(binding = 2) uniform sampler2D u_surface_world;  // world xyz, height fraction
layout(binding = 3) uniform sampler2D u_surface_normal; // unit normal, 1 where the terrain drew
uniform vec3 u_eye;
uniform vec3 u_to_light; // default sun, when no lighting plugin offers a light list
uniform vec3 u_light_color;
uniform vec3 u_ambient;
uniform float u_sand_level;
uniform float u_blend;
layout(location = 0) out vec4 o_color;

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec4 normal = texelFetch(u_surface_normal, p, 0);
    // Depth < 1 from another surface drawn before the terrain, which the terrain did not cover.
    if (normal.w == 0.0) {
        discard;
    }
    vec4 world = texelFetch(u_surface_world, p, 0);
    vec3 n = normal.xyz;
    vec3 albedo = terrain_albedo(world.w, 1.0f - n.y, u_sand_level, u_blend);
#ifdef ATOLL_LIGHTS
    o_color = vec4(atoll_shade(world.xyz, n, u_eye - world.xyz, albedo), 1.0);
#else
    o_color = vec4(terrain_shade(albedo, n, u_to_light, u_light_color, u_ambient), 1.0);
#endif
}

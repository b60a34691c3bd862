#version 450 core
// Lit by the lighting plugin's light list when it exists (ATOLL_LIGHTS), else by a default sun;
// the wireframe view draws the triangles' edges in one colour.
#include "atoll/common.glsl"
#include "atoll/lighting.glsl"
#include "atoll/lights_block.glsl"

in vec3 v_world;
in vec3 v_normal;
uniform vec3 u_albedo;
uniform vec3 u_eye;
uniform vec3 u_to_light;
uniform vec3 u_light_color;
uniform vec3 u_ambient;
uniform bool u_wireframe;
uniform vec3 u_wire_color;
layout(location = 0) out vec4 o_color;

void main() {
    if (u_wireframe) {
        o_color = vec4(u_wire_color, 1.0);
        return;
    }
    vec3 n = safe_normalize(v_normal, vec3(0.0f, 1.0f, 0.0f));
#ifdef ATOLL_LIGHTS
    vec3 c = atoll_shade(v_world, n, u_eye - v_world, u_albedo);
#else
    float lambert = max(dot(n, safe_normalize(u_to_light, vec3(0.0f, 1.0f, 0.0f))), 0.0f);
    vec3 c = u_albedo * (u_ambient + u_light_color * lambert);
#endif
    o_color = vec4(c, 1.0);
}

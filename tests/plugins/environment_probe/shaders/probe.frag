#version 450 core
#include "atoll/common.glsl"
#include "atoll/environment.glsl"
#include "atoll/environment_block.glsl"

uniform int u_mode;
uniform vec3 u_base_color;
uniform float u_metallic;
uniform float u_roughness;
uniform vec2 u_viewport;
layout(location = 0) out vec4 o_color;

void main() {
#ifdef ATOLL_ENVIRONMENT
    vec2 uv = gl_FragCoord.xy / u_viewport;
    // Equirectangular: longitude across, latitude up (-90 at the bottom row).
    float lon = (uv.x * 2.0 - 1.0) * ATOLL_PI, lat = (uv.y - 0.5) * ATOLL_PI;
    vec3 dir = vec3(cos(lat) * sin(lon), sin(lat), -cos(lat) * cos(lon));
    vec3 c = vec3(0.0);
    if (u_mode == 0) {
        vec2 p = uv * 2.0 - 1.0;
        float r2 = dot(p, p);
        if (r2 >= 1.0) discard;
        vec3 n = vec3(p, sqrt(1.0 - r2));
        c = atoll_environment_light(n, vec3(0.0, 0.0, 1.0), u_base_color, u_metallic, u_roughness, 1.0);
    } else if (u_mode == 1) {
        c = atoll_environment_radiance(dir, u_roughness);
    } else if (u_mode == 2) {
        c = atoll_environment_diffuse(dir);
    } else {
        vec2 at = (gl_FragCoord.xy - 0.5) / (u_viewport - 1.0);
        c = vec3(atoll_environment_dfg(at.x, at.y), 0.0);
    }
    o_color = vec4(c, 1.0);
#else
    o_color = vec4(0.25, 0.5, 0.75, 1.0);
#endif
}

#version 450 core
// One triangle covering the viewport; no vertex buffer needed. With a light list (ATOLL_LIGHTS)
// it also finds the sun, once per vertex rather than once per pixel.
#ifdef ATOLL_LIGHTS
#include "atoll/common.glsl"
#include "atoll/lighting.glsl"
#include "atoll/lights_block.glsl"
#include "sun.glsl"
flat out vec3 v_to_sun;
flat out vec3 v_sun_radiance;
#endif
void main() {
    vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    gl_Position = vec4(p * 2.0 - 1.0, 1.0, 1.0);
#ifdef ATOLL_LIGHTS
    sky_find_sun(v_to_sun, v_sun_radiance);
#endif
}

#version 450 core
#include "atoll/common.glsl"

uniform mat4 u_inverse_view_projection;
uniform vec3 u_camera_position;
uniform vec2 u_viewport;
uniform vec3 u_zenith;
uniform vec3 u_horizon;
uniform vec3 u_ground;
uniform float u_sharpness;
uniform float u_exposure;

layout(location = 0) out vec4 o_color;

void main() {
    vec2 ndc = gl_FragCoord.xy / u_viewport * 2.0 - 1.0;
    vec4 far_point = u_inverse_view_projection * vec4(ndc, 1.0, 1.0);
    vec3 direction = far_point.xyz / far_point.w - u_camera_position;
    o_color = vec4(sky_gradient(direction, u_horizon, u_zenith, u_ground, u_sharpness) * u_exposure, 1.0);
}

#version 450 core
#include "atoll/common.glsl"
#include "gradient.glsl"
#ifdef ATOLL_LIGHTS
#include "sun_light.glsl"
#endif

uniform mat4 u_inverse_view_projection;
uniform vec3 u_camera_position;
uniform vec2 u_viewport;
uniform float u_exposure;

layout(location = 0) out vec4 o_color;

void main() {
    vec2 ndc = gl_FragCoord.xy / u_viewport * 2.0 - 1.0;
    vec4 far_point = u_inverse_view_projection * vec4(ndc, 1.0, 1.0);
    vec3 direction = far_point.xyz / far_point.w - u_camera_position;
    vec3 color = sky_base(direction);
#ifdef ATOLL_LIGHTS
    color += sky_sun(safe_normalize(direction, vec3(0.0, 0.0, 1.0)), true);
#endif
    o_color = vec4(color * u_exposure, 1.0);
}

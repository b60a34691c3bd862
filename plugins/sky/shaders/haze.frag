#version 450 core
// Aerial perspective over the opaque scene: blends (src alpha, one minus src alpha) the sky's
// colour in the view direction over each surface by haze_amount of its distance, which comes
// from the depth through the inverse view-projection. Sky pixels (depth 1) are left alone: the
// pass's depth test (GL_GREATER at the far plane) does not shade them.
#include "atoll/common.glsl"
#include "gradient.glsl"
#include "haze.glsl"
#ifdef ATOLL_LIGHTS
#include "sun_light.glsl"
#endif

layout(binding = 0) uniform sampler2D u_depth;
uniform mat4 u_inverse_view_projection;
uniform vec3 u_camera_position;
uniform vec2 u_viewport;
uniform float u_exposure;
uniform vec2 u_haze; // density per world unit at height 0, height falloff per world unit

layout(location = 0) out vec4 o_color;

void main() {
    float depth = texelFetch(u_depth, ivec2(gl_FragCoord.xy), 0).r;
    vec3 ndc = vec3(gl_FragCoord.xy / u_viewport, depth) * 2.0 - 1.0;
    vec4 world = u_inverse_view_projection * vec4(ndc, 1.0);
    vec3 ray = world.xyz / world.w - u_camera_position;
    float dist = length(ray);
    vec3 d = safe_normalize(ray, vec3(0.0, 0.0, 1.0));
    float amount = haze_amount(u_haze.x, u_haze.y, u_camera_position.y, d.y, dist);
    // Light scattered towards the eye is the sky's at the horizon or above: below it the sky
    // shows its ground colour, which is what the haze hides, not what it glows with.
    vec3 up = vec3(d.x, max(d.y, 0.0), d.z);
    vec3 color = sky_base(up);
#ifdef ATOLL_LIGHTS
    color += sky_sun(d, false);
#endif
    o_color = vec4(color * u_exposure, amount);
}

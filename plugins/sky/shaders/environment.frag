#version 450 core
// One face of the environment's radiance cube: the sky's gradient without the sun (the sun
// reaches surfaces as the lighting plugin's light).
#include "atoll/common.glsl"
#include "atoll/environment.glsl"
#include "gradient.glsl"

uniform int u_face;
uniform float u_size;
uniform float u_exposure;

layout(location = 0) out vec4 o_color;

void main() {
    vec2 st = gl_FragCoord.xy / u_size * 2.0 - 1.0;
    vec3 d = normalize(cube_direction(u_face, st.x, st.y));
    o_color = vec4(sky_base(d) * u_exposure, 1.0);
}

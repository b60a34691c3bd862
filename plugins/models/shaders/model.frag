#version 450 core
// glTF base colour (factor times COLOR_0 times the sRGB texture, decoded by the sampler) with
// alpha mask; lit
// by the lighting plugin's light list when it exists (ATOLL_LIGHTS), else by a default sun.
#include "atoll/common.glsl"
#include "atoll/lighting.glsl"
#include "atoll/lights_block.glsl"

in vec3 v_world;
in vec3 v_normal;
in vec2 v_uv;
in vec4 v_color;
uniform vec4 u_base_color;
uniform sampler2D u_base_texture;
uniform int u_has_texture;
uniform float u_cutoff; // alpha below it is discarded; negative when the material is opaque
uniform vec3 u_eye;
uniform vec3 u_to_light;
uniform vec3 u_light_color;
uniform vec3 u_ambient;
uniform int u_blend; // alphaMode BLEND: the alpha goes to the blending, else the surface is opaque
layout(location = 0) out vec4 o_color;

void main() {
    vec4 base = u_base_color * v_color;
    if (u_has_texture != 0) base *= texture(u_base_texture, v_uv);
    if (base.a < u_cutoff) discard;
    // A back face (drawn only when the material is double-sided) is lit as seen from the eye.
    vec3 n = safe_normalize(v_normal, vec3(0.0f, 1.0f, 0.0f));
    if (!gl_FrontFacing) n = -n;
#ifdef ATOLL_LIGHTS
    vec3 c = atoll_shade(v_world, n, u_eye - v_world, base.rgb);
#else
    float lambert = max(dot(n, safe_normalize(u_to_light, vec3(0.0f, 1.0f, 0.0f))), 0.0f);
    vec3 c = base.rgb * (u_ambient + u_light_color * lambert);
#endif
    o_color = vec4(c, u_blend != 0 ? base.a : 1.0);
}

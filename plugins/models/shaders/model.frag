#version 450 core
// glTF's metallic-roughness material: base colour (factor times COLOR_0 times the sRGB
// texture, decoded by the sampler) with alpha mask, metallic and roughness (factors times the
// texture's B and G), the normal map in the vertex's tangent frame, occlusion and emission;
// shaded by the physically based BRDF (atoll/brdf.glsl), or with MODELS_BLINN_PHONG by the
// lighting contract's Blinn-Phong on the base colour alone. Lit by the lighting plugin's light
// list when it exists (ATOLL_LIGHTS), else by a default sun; the BRDF's ambient light is the
// sky's environment when it exists (ATOLL_ENVIRONMENT), else a uniform colour.
#include "atoll/common.glsl"
#include "atoll/lighting.glsl"
#include "atoll/brdf.glsl"
#include "atoll/lights_block.glsl"
#include "atoll/environment.glsl"
#include "atoll/environment_block.glsl"

in vec3 v_world;
in vec3 v_normal;
in vec2 v_uv;
in vec2 v_uv0;
in vec2 v_uv1;
in vec4 v_color;
in vec3 v_tangent;
in vec3 v_bitangent;
uniform vec4 u_base_color;
uniform sampler2D u_base_texture;
uniform int u_has_texture;
uniform float u_cutoff; // alpha below it is discarded; negative when the material is opaque
uniform vec3 u_eye;
uniform vec3 u_to_light;
uniform vec3 u_light_color;
uniform vec3 u_ambient;
uniform int u_blend; // alphaMode BLEND: the alpha goes to the blending, else the surface is opaque

// The material's other textures, each with its TEXCOORD_n and KHR_texture_transform; a texture
// the material lacks has u_has_map[i] = 0. 0 metallic-roughness, 1 normal, 2 occlusion, 3 emissive.
uniform sampler2D u_maps[4];
uniform int u_has_map[4];
uniform int u_map_uv_set[4];
uniform mat3 u_map_uv_transform[4];
uniform float u_metallic;
uniform float u_roughness;
uniform float u_normal_scale;
uniform float u_occlusion_strength;
uniform vec3 u_emissive;
layout(location = 0) out vec4 o_color;

vec4 map(int i) {
    vec2 uv = (u_map_uv_transform[i] * vec3(u_map_uv_set[i] == 1 ? v_uv1 : v_uv0, 1.0)).xy;
    return texture(u_maps[i], uv);
}

void main() {
    vec4 base = u_base_color * v_color;
    if (u_has_texture != 0) base *= texture(u_base_texture, v_uv);
    if (base.a < u_cutoff) discard;
    // A back face (drawn only when the material is double-sided) is lit as seen from the eye:
    // its whole tangent frame turns over.
    float side = gl_FrontFacing ? 1.0 : -1.0;
    vec3 n = side * safe_normalize(v_normal, vec3(0.0f, 1.0f, 0.0f));
    vec3 to_view = u_eye - v_world;
#ifdef MODELS_BLINN_PHONG
#ifdef ATOLL_LIGHTS
    vec3 c = atoll_shade(v_world, n, to_view, base.rgb);
#else
    float lambert = max(dot(n, safe_normalize(u_to_light, vec3(0.0f, 1.0f, 0.0f))), 0.0f);
    vec3 c = base.rgb * (u_ambient + u_light_color * lambert);
#endif
#else
    if (u_has_map[1] != 0 && dot(v_tangent, v_tangent) > 0.0) {
        vec3 t = side * v_tangent, b = side * v_bitangent;
        vec3 tn = map(1).xyz * 2.0 - 1.0;
        tn.xy *= u_normal_scale;
        n = safe_normalize(t * tn.x + b * tn.y + n * tn.z, n);
    }
    AtollMaterial m = atoll_material(base.rgb, u_metallic, u_roughness);
    if (u_has_map[0] != 0) {
        vec4 mr = map(0);
        m.roughness *= mr.g;
        m.metallic *= mr.b;
    }
    if (u_has_map[2] != 0) m.occlusion = 1.0 + u_occlusion_strength * (map(2).r - 1.0);
    m.emissive = u_emissive;
    if (u_has_map[3] != 0) m.emissive *= map(3).rgb;
#ifdef ATOLL_ENVIRONMENT
    // The sky's light from every direction in place of a uniform ambient colour.
    vec3 ambient = atoll_environment_light(n, to_view, m.base_color, m.metallic, m.roughness, m.occlusion);
#elif defined(ATOLL_LIGHTS)
    vec3 ambient = brdf_ambient(n, to_view, m, atoll_ambient.rgb);
#else
    vec3 ambient = brdf_ambient(n, to_view, m, u_ambient);
#endif
#ifdef ATOLL_LIGHTS
    vec3 c = atoll_shade_brdf_over(ambient + m.emissive, v_world, n, to_view, m);
#else
    vec3 sun = u_light_color * ATOLL_PI * brdf_evaluate(n, u_to_light, to_view, m);
    vec3 c = ambient + sun + m.emissive;
#endif
#endif
    o_color = vec4(c, u_blend != 0 ? base.a : 1.0);
}

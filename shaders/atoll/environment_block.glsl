// The environment contract as a lit shader reads it (GLSL only; the math is in
// atoll/environment.glsl, include atoll/common.glsl and it first). Compiled in only where the
// environment exists: a lit pass defines ATOLL_ENVIRONMENT when atl::environment::available()
// says so (atoll/environment.hpp binds the three resources at the numbers below).
//   "environment.irradiance"  uniform block: layout version, specular levels, cube size, samples;
//                             then the radiance's 9 SH coefficients (rgb in xyz)
//   "environment.specular"    cube map, level k prefiltered for perceptual roughness k / (levels - 1)
//   "environment.brdf"        2D table: (A, B) at u = n.v, v = perceptual roughness, texel centres
//                             at both ends (texel 0 is 0, the last is 1)
#ifndef ATOLL_ENVIRONMENT_BLOCK_GLSL
#define ATOLL_ENVIRONMENT_BLOCK_GLSL

#define ATOLL_ENVIRONMENT_BINDING 7
#define ATOLL_ENVIRONMENT_SPECULAR_UNIT 10
#define ATOLL_ENVIRONMENT_BRDF_UNIT 11

#ifdef ATOLL_ENVIRONMENT
layout(std140, binding = ATOLL_ENVIRONMENT_BINDING) uniform AtollEnvironment {
    uvec4 atoll_environment_info; // layout version, specular levels, cube size, prefilter samples
    vec4 atoll_environment_sh[9];
};
layout(binding = ATOLL_ENVIRONMENT_SPECULAR_UNIT) uniform samplerCube atoll_environment_specular;
layout(binding = ATOLL_ENVIRONMENT_BRDF_UNIT) uniform sampler2D atoll_environment_brdf;

// What a white Lambert surface facing `n` reflects of the environment.
vec3 atoll_environment_diffuse(vec3 n)
{
    return sh_irradiance_over_pi(atoll_environment_sh, n);
}

// The environment's radiance around direction `r`, prefiltered for perceptual roughness.
vec3 atoll_environment_radiance(vec3 r, float roughness)
{
    float lod = saturate(roughness) * float(atoll_environment_info.y - 1u);
    return textureLod(atoll_environment_specular, safe_normalize(r, vec3(0.0, 1.0, 0.0)), lod).rgb;
}

// The split-sum table's (A, B).
vec2 atoll_environment_dfg(float n_dot_v, float roughness)
{
    vec2 size = vec2(textureSize(atoll_environment_brdf, 0));
    vec2 uv = (vec2(saturate(n_dot_v), saturate(roughness)) * (size - 1.0) + 0.5) / size;
    return textureLod(atoll_environment_brdf, uv, 0.0).rg;
}

// A metallic-roughness surface lit by the environment alone (environment_shade): `n` the unit
// normal, `to_view` towards the eye.
vec3 atoll_environment_light(vec3 n, vec3 to_view, vec3 base_color, float metallic, float roughness,
                             float occlusion)
{
    vec3 v = safe_normalize(to_view, n);
    float n_dot_v = max(dot(n, v), 1e-4);
    vec3 r = reflect(-v, n);
    return environment_shade(atoll_environment_diffuse(n), atoll_environment_radiance(r, roughness),
                             atoll_environment_dfg(n_dot_v, roughness), base_color, metallic, occlusion);
}
#endif // ATOLL_ENVIRONMENT

#endif // ATOLL_ENVIRONMENT_BLOCK_GLSL

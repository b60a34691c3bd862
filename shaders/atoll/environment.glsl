// Atoll light from the environment: the math both sides of the environment contract share
// (atoll/environment.hpp). Dual-compiled as GLSL and as C++ (the subset rules at the top of
// common.glsl), so CPU tests call the code the GPU runs. The GLSL-only part that reads the
// published resources is atoll/environment_block.glsl.
//
// Conventions:
//   * Irradiance is 9 real spherical-harmonic coefficients (bands 0..2) of the environment's
//     radiance L(d), RGB, in the order sh_basis numbers them; irradiance E(n) is their
//     convolution with the clamped cosine (Ramamoorthi and Hanrahan 2001), so a uniform
//     radiance L gives E = pi * L and a Lambert surface of albedo a reflects a * E / pi.
//   * Cube faces are numbered and oriented as GL's (+X, -X, +Y, -Y, +Z, -Z); s, t in [-1, 1]
//     are the face coordinates of the GL specification's cube-map selection.
//   * The split-sum table holds (A, B) with F0 * A + B the directional albedo of GGX specular
//     (height-correlated Smith visibility, Schlick Fresnel) at (n.v, perceptual roughness).
#ifndef ATOLL_ENVIRONMENT_GLSL
#define ATOLL_ENVIRONMENT_GLSL

// Needs atoll/common.glsl included first.

// Real SH basis function i (0: l=0; 1..3: l=1, m=-1,0,1; 4..8: l=2, m=-2..2) at unit d.
ATOLL_FN float sh_basis(int i, vec3 d)
{
    if (i == 0) return 0.282094792f;
    if (i == 1) return 0.488602512f * d.y;
    if (i == 2) return 0.488602512f * d.z;
    if (i == 3) return 0.488602512f * d.x;
    if (i == 4) return 1.092548431f * d.x * d.y;
    if (i == 5) return 1.092548431f * d.y * d.z;
    if (i == 6) return 0.315391565f * (3.0f * d.z * d.z - 1.0f);
    if (i == 7) return 1.092548431f * d.x * d.z;
    return 0.546274215f * (d.x * d.x - d.y * d.y);
}

// The clamped cosine's SH coefficients per band (pi, 2 pi / 3, pi / 4), for basis function i.
ATOLL_FN float sh_cosine_band(int i)
{
    return i == 0 ? ATOLL_PI : (i < 4 ? 2.0f * ATOLL_PI / 3.0f : ATOLL_PI / 4.0f);
}

// Irradiance E(n) divided by pi (what a white Lambert surface reflects) from the radiance's
// coefficients `sh` (rgb in xyz): sum over i of sh_cosine_band(i) / pi * sh_basis(i, n) * sh[i],
// written out (a loop over the basis's branches runs per pixel lane on llvmpipe). Never
// negative: band-limited ringing below 0 is clamped.
ATOLL_FN vec3 sh_irradiance_over_pi(vec4 sh[9], vec3 n)
{
    vec3 d = safe_normalize(n, vec3(0.0f, 1.0f, 0.0f));
    // Band factors 1, 2/3, 1/4 times the basis constants.
    const float c0 = 0.282094792f;
    const float c1 = 0.325735008f;  // 2/3 * 0.488602512
    const float c2 = 0.273137108f;  // 1/4 * 1.092548431
    const float c20 = 0.078847891f; // 1/4 * 0.315391565
    const float c22 = 0.136568554f; // 1/4 * 0.546274215
    vec3 e = vec3(sh[0]) * c0;
    e += (vec3(sh[1]) * d.y + vec3(sh[2]) * d.z + vec3(sh[3]) * d.x) * c1;
    e += (vec3(sh[4]) * (d.x * d.y) + vec3(sh[5]) * (d.y * d.z) + vec3(sh[7]) * (d.x * d.z)) * c2;
    e += vec3(sh[6]) * ((3.0f * d.z * d.z - 1.0f) * c20) + vec3(sh[8]) * ((d.x * d.x - d.y * d.y) * c22);
    return max(e, vec3(0.0f));
}

// Direction through face coordinates (s, t) of cube face `face`, not normalised.
ATOLL_FN vec3 cube_direction(int face, float s, float t)
{
    if (face == 0) return vec3(1.0f, -t, -s);
    if (face == 1) return vec3(-1.0f, -t, s);
    if (face == 2) return vec3(s, 1.0f, t);
    if (face == 3) return vec3(s, -1.0f, -t);
    if (face == 4) return vec3(s, -t, 1.0f);
    return vec3(-s, -t, -1.0f);
}

// Direction through the centre of texel (x, y) of a face `size` texels wide (row 0 at t = -1).
ATOLL_FN vec3 cube_texel_direction(int face, int x, int y, int size)
{
    float s = (2.0f * (float(x) + 0.5f)) / float(size) - 1.0f;
    float t = (2.0f * (float(y) + 0.5f)) / float(size) - 1.0f;
    return normalize(cube_direction(face, s, t));
}

// Solid angle of the face region [0, s] x [0, t]: the integral of the face's area element seen
// from the cube's centre, ds dt / (1 + s^2 + t^2)^(3/2), in closed form.
ATOLL_FN float cube_corner_area(float s, float t)
{
    return atan(s * t, sqrt(s * s + t * t + 1.0f));
}

// Exact solid angle of texel (x, y) of a face `size` texels wide; all 6 size^2 sum to 4 pi.
ATOLL_FN float cube_texel_solid_angle(int x, int y, int size)
{
    float inv = 2.0f / float(size);
    float s0 = float(x) * inv - 1.0f;
    float t0 = float(y) * inv - 1.0f;
    float s1 = s0 + inv;
    float t1 = t0 + inv;
    return cube_corner_area(s0, t0) - cube_corner_area(s0, t1) - cube_corner_area(s1, t0) +
           cube_corner_area(s1, t1);
}

// Light a surface receives from the environment, given what the environment offers at it:
// `irradiance_over_pi` (sh_irradiance_over_pi at the normal), `prefiltered` (the specular cube
// in the reflected direction at the surface's roughness) and `dfg` (the split-sum table's A, B
// at n.v and roughness). Metallic-roughness as glTF mixes it: a dielectric (F0 0.04, diffuse
// base colour) and a metal (F0 the base colour) blended by `metallic`. Specular albedo is
// compensated for the energy single-scattering GGX loses at high roughness (Fdez-Aguera 2019,
// as in Filament: times 1 + F0 (1 / (A + B) - 1)), and the dielectric's diffuse takes what its
// specular does not reflect, so a white surface under a uniform white environment returns that
// environment's radiance at every roughness and metallic (the white furnace), and never more.
ATOLL_FN vec3 environment_specular_albedo(vec3 f0, vec2 dfg)
{
    float ab = dfg.x + dfg.y;
    vec3 compensation = vec3(1.0f) + f0 * (ab > 1e-4f ? 1.0f / ab - 1.0f : 0.0f);
    return min((f0 * dfg.x + vec3(dfg.y)) * compensation, vec3(1.0f));
}

ATOLL_FN vec3 environment_shade(vec3 irradiance_over_pi, vec3 prefiltered, vec2 dfg, vec3 base_color,
                                float metallic, float occlusion)
{
    vec3 dielectric_specular = environment_specular_albedo(vec3(0.04f), dfg);
    vec3 dielectric = irradiance_over_pi * base_color * (vec3(1.0f) - dielectric_specular) +
                      prefiltered * dielectric_specular;
    vec3 metal = prefiltered * environment_specular_albedo(base_color, dfg);
    return mix(dielectric, metal, saturate(metallic)) * saturate(occlusion);
}

// Schlick's Fresnel with a scalar F0 (water: 0.02), 1 at grazing incidence.
ATOLL_FN float fresnel_schlick(float f0, float cos_theta)
{
    float c = 1.0f - saturate(cos_theta);
    float c2 = c * c;
    return f0 + (1.0f - f0) * (c2 * c2 * c);
}

#endif // ATOLL_ENVIRONMENT_GLSL

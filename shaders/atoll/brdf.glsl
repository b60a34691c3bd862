// Atoll's physically based BRDF, beside lighting.glsl's Blinn-Phong: the specular lobe of a
// microfacet surface with the GGX (Trowbridge-Reitz) distribution, the height-correlated Smith
// visibility and Schlick's Fresnel, over a Lambert diffuse lobe, in the metallic-roughness
// parameterisation glTF 2.0 uses, as "Physically Based Rendering in Filament" (Guy and Agopian)
// writes them. Dual-compiled as GLSL and as C++ (atoll/brdf.hpp), following the subset rules at
// the top of common.glsl, so CPU tests call the exact code the GPU runs. Needs atoll/common.glsl
// and atoll/lighting.glsl included first.
//
// Units: a light's colour * intensity is what lighting.glsl's Blinn-Phong multiplies a white
// Lambert surface facing the light by, so it is taken here as the illuminance divided by pi: a
// white, rough, non-metallic surface facing a light shades the same under both models.
#ifndef ATOLL_BRDF_GLSL
#define ATOLL_BRDF_GLSL

// Perceptual roughness is clamped to this before shading (Filament's desktop
// MIN_PERCEPTUAL_ROUGHNESS), so GGX's peak 1 / (pi a^2) stays finite in 32-bit floats.
const float ATOLL_MIN_ROUGHNESS = 0.045f;

// One light's reflected radiance is capped per channel at this, so the sum over the light list
// stays finite in an RGBA16F target (max 65504) even for a mirror-like highlight of a light
// touching the surface (lighting.glsl caps the falloff at ATOLL_MAX_ATTENUATION for the same
// reason).
const float ATOLL_MAX_RADIANCE = 4096.0f;

// A surface as the BRDF sees it (glTF's metallic-roughness model), all linear.
struct AtollMaterial {
    vec3 base_color;  // albedo of a dielectric, specular colour of a metal
    float metallic;   // 0 dielectric .. 1 metal
    float roughness;  // perceptual roughness 0 (mirror) .. 1; alpha = roughness^2
    float occlusion;  // ambient occlusion: the fraction of the ambient light that arrives
    vec3 emissive;    // radiance the surface emits, added to what it reflects
    float reflectance; // dielectric F0 = 0.16 reflectance^2 (0.5: F0 = 0.04, glTF's)
};

// A material of base colour, metallic and roughness; no occlusion, no emission, glTF's F0.
ATOLL_FN AtollMaterial atoll_material(vec3 base_color, float metallic, float roughness)
{
    AtollMaterial m;
    m.base_color = base_color;
    m.metallic = metallic;
    m.roughness = roughness;
    m.occlusion = 1.0f;
    m.emissive = vec3(0.0f);
    m.reflectance = 0.5f;
    return m;
}

// GGX normal distribution D(h) for alpha `a` (Walter et al. 2007): a^2 / (pi ((n.h)^2 (a^2 - 1) + 1)^2).
// a = 1 gives 1 / pi everywhere (uniform over the hemisphere); a = 0 gives 0 off the normal.
ATOLL_FN float brdf_distribution_ggx(float noh, float a)
{
    float a2 = a * a;
    float f = (noh * a2 - noh) * noh + 1.0f;
    return f > 0.0f ? a2 / (ATOLL_PI * f * f) : 0.0f;
}

// Height-correlated Smith visibility V = G / (4 n.l n.v) for GGX (Heitz 2014):
// 0.5 / (n.l sqrt((n.v)^2 (1 - a^2) + a^2) + n.v sqrt((n.l)^2 (1 - a^2) + a^2)).
// a = 0 gives 1 / (4 n.l n.v) (no shadowing), a = 1 gives 0.5 / (n.l + n.v).
ATOLL_FN float brdf_visibility_smith_ggx(float nov, float nol, float a)
{
    float a2 = a * a;
    float ggxl = nov * sqrt((nol - nol * a2) * nol + a2);
    float ggxv = nol * sqrt((nov - nov * a2) * nov + a2);
    float d = ggxv + ggxl;
    return d > 0.0f ? 0.5f / d : 0.0f;
}

// Schlick's Fresnel: f0 at normal incidence (u = v.h = 1), f90 at grazing (u = 0).
ATOLL_FN vec3 brdf_fresnel_schlick(vec3 f0, float f90, float u)
{
    float x = 1.0f - saturate(u);
    float x2 = x * x;
    return f0 + (vec3(f90) - f0) * (x2 * x2 * x);
}

// Lambert's diffuse lobe: 1 / pi.
ATOLL_FN float brdf_diffuse_lambert()
{
    return 1.0f / ATOLL_PI;
}

// The diffuse albedo and the specular F0 of a material: metals have no diffuse and tint their
// reflection, dielectrics reflect 0.16 reflectance^2 uncoloured.
ATOLL_FN vec3 brdf_diffuse_color(AtollMaterial m)
{
    return m.base_color * (1.0f - saturate(m.metallic));
}
ATOLL_FN vec3 brdf_f0(AtollMaterial m)
{
    float r = saturate(m.reflectance);
    return mix(vec3(0.16f * r * r), m.base_color, saturate(m.metallic));
}

// f(v, l) n.l for a light from `to_light` seen from `to_view`: the reflected radiance per unit
// of illuminance. x: the diffuse and specular lobes summed (rgb). Zero normal, light or view
// direction fall back to defined directions as blinn_phong's do; nothing on the unlit side.
ATOLL_FN vec3 brdf_evaluate(vec3 normal, vec3 to_light, vec3 to_view, AtollMaterial m)
{
    vec3 n = safe_normalize(normal, vec3(0.0f, 1.0f, 0.0f));
    vec3 l = safe_normalize(to_light, n);
    vec3 v = safe_normalize(to_view, n);
    float nol = dot(n, l);
    if (!(nol > 0.0f)) {
        return vec3(0.0f);
    }
    vec3 h = safe_normalize(l + v, n);
    // Filament's n.v: a view below the horizon (an interpolated normal turned away) still
    // gets a defined, small lobe instead of 0/0.
    float nov = abs(dot(n, v)) + 1e-5f;
    float noh = saturate(dot(n, h));
    float loh = saturate(dot(l, h));
    float r = clamp(m.roughness, ATOLL_MIN_ROUGHNESS, 1.0f);
    float a = r * r;
    vec3 f = brdf_fresnel_schlick(brdf_f0(m), 1.0f, loh);
    vec3 specular = f * (brdf_distribution_ggx(noh, a) * brdf_visibility_smith_ggx(nov, min(nol, 1.0f), a));
    vec3 diffuse = brdf_diffuse_color(m) * brdf_diffuse_lambert();
    return (diffuse + specular) * min(nol, 1.0f);
}

// The specular part of the hemisphere's reflection under a uniform environment, as a
// function of n.v and roughness (Karis 2014, "Physically Based Shading on Mobile": the analytic
// fit of the split-sum table): F0 * x + y. Used for the ambient light until an environment gives
// a prefiltered one, so a metal under ambient light is not black.
ATOLL_FN vec3 brdf_ambient_specular(vec3 f0, float nov, float roughness)
{
    vec4 c0 = vec4(-1.0f, -0.0275f, -0.572f, 0.022f);
    vec4 c1 = vec4(1.0f, 0.0425f, 1.04f, -0.04f);
    vec4 r = saturate(roughness) * c0 + c1;
    float a004 = min(r.x * r.x, exp(-9.28f * 0.693147f * saturate(nov))) * r.x + r.y;
    float ax = -1.04f * a004 + r.z;
    float ay = 1.04f * a004 + r.w;
    return f0 * ax + vec3(ay);
}

// What a uniform ambient light reflects: the diffuse albedo plus the specular fit, times the
// material's occlusion.
ATOLL_FN vec3 brdf_ambient(vec3 normal, vec3 to_view, AtollMaterial m, vec3 ambient)
{
    vec3 n = safe_normalize(normal, vec3(0.0f, 1.0f, 0.0f));
    vec3 v = safe_normalize(to_view, n);
    float nov = saturate(dot(n, v));
    vec3 reflected = brdf_diffuse_color(m) + brdf_ambient_specular(brdf_f0(m), nov, m.roughness);
    return ambient * reflected * saturate(m.occlusion);
}

// One light's reflected radiance at `world` under the BRDF, `shadow` in [0, 1] already looked up:
// the same incidence (falloff, range, cone) as lighting.glsl's light_contribution. The Blinn-Phong
// parameters (specular strength, shininess) are not used: the material's roughness decides.
ATOLL_FN vec3 brdf_light_contribution(AtollLight light, vec3 world, vec3 normal, vec3 to_view, AtollMaterial m,
                                      float shadow)
{
    vec4 incidence = light_incidence(light, world);
    vec3 illuminance = vec3(light.color_intensity) * (light.color_intensity.w * incidence.w * shadow * ATOLL_PI);
    vec3 c = illuminance * brdf_evaluate(normal, vec3(incidence), to_view, m);
    return min(c, vec3(ATOLL_MAX_RADIANCE));
}

#endif // ATOLL_BRDF_GLSL

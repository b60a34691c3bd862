// The water's surface math, compiled both as GLSL (water.vert includes it) and as C++ over GLM
// (water_math.hpp), so CPU tests and the README's numbers use the code the GPU runs. Follows the
// subset rules at the top of atoll/common.glsl (f suffixes, no out parameters, no swizzle
// assignment); needs atoll/common.glsl included first.
#ifndef WATER_MATH_GLSL
#define WATER_MATH_GLSL

const float WATER_TAU = 6.283185307f;

// ---- Gerstner waves (GPU Gems 1, ch. 1) --------------------------------------------------
// One wave as two vec4s: a = (direction x, direction z, wavenumber k = 2 pi / wavelength,
// amplitude A), b = (Q, phase, 0, 0), where Q is GPU Gems' Q_i (horizontal displacement Q A) and
// the phase, omega t wrapped to [0, 2 pi), is computed on the CPU in double. The argument at the
// rest position p is k (D . p) - phase. The surface folds over itself where the sum of Q k A
// over the waves exceeds 1 (the self-intersection limit).

ATOLL_FN float gerstner_theta(vec2 p, vec4 a, vec4 b)
{
    return a.z * (a.x * p.x + a.y * p.y) - b.y;
}

// Displacement of the rest point (p.x, 0, p.y) by one wave.
ATOLL_FN vec3 gerstner_offset(vec2 p, vec4 a, vec4 b)
{
    float t = gerstner_theta(p, a, b);
    float qa = b.x * a.w * cos(t);
    return vec3(qa * a.x, a.w * sin(t), qa * a.y);
}

// One wave's share of the surface's partial derivatives dP/dx and dP/dz at the rest point
// (dP/dx starts at (1, 0, 0), dP/dz at (0, 0, 1)); the exact normal is cross(dP/dz, dP/dx),
// not GPU Gems' approximation evaluated at the displaced point.
ATOLL_FN vec3 gerstner_dpdx(vec2 p, vec4 a, vec4 b)
{
    float t = gerstner_theta(p, a, b);
    float ka = a.z * a.w;
    float s = sin(t);
    return vec3(-b.x * ka * a.x * a.x * s, ka * a.x * cos(t), -b.x * ka * a.x * a.y * s);
}

ATOLL_FN vec3 gerstner_dpdz(vec2 p, vec4 a, vec4 b)
{
    float t = gerstner_theta(p, a, b);
    float ka = a.z * a.w;
    float s = sin(t);
    return vec3(-b.x * ka * a.x * a.y * s, ka * a.y * cos(t), -b.x * ka * a.y * a.y * s);
}

// The unit normal from the partial derivatives; where they are parallel (a crest at exactly
// the self-intersection limit, where dP/dx vanishes) the normal is undefined and points up.
ATOLL_FN vec3 surface_normal(vec3 dpdx, vec3 dpdz)
{
    vec3 n = cross(dpdz, dpdx);
    if (!(n.y >= 0.0f)) {
        n = -n; // past the limit the surface is folded: keep the normal facing up
    }
    return safe_normalize(n, vec3(0.0f, 1.0f, 0.0f));
}

// ---- Level of detail -------------------------------------------------------------------------
// The grid's spacing grows with the distance from the camera beyond `lod_distance` (0: never);
// a wave too short for it would alias into long false waves, so it fades out instead: whole at
// four samples per wavelength and more, gone at two (Nyquist). The fade is a function of the
// rest position (not of a tile's level), so neighbouring tiles agree where they meet.
ATOLL_FN float lod_spacing(float distance_to_eye, float cell, float lod_distance)
{
    if (!(lod_distance > 0.0f)) {
        return 0.0f;
    }
    return cell * max(1.0f, distance_to_eye / lod_distance);
}

ATOLL_FN float wave_fade(float wavenumber, float spacing)
{
    if (!(spacing > 0.0f)) {
        return 1.0f;
    }
    // wavelength / spacing = 2 pi / (k s): 1 at >= 4 samples per wavelength, 0 at <= 2.
    return saturate(WATER_TAU / (wavenumber * spacing) * 0.5f - 1.0f);
}

// ---- The reference scene's blend of two heightmaps ---------------------------------------
// Each heightmap is a sum of cosines c = (k x, k z, amplitude, phase), tileable and generated
// from the seed; h = sum a cos(k . p + phase), so its gradient is exact.

// (height, dh/dx, dh/dz) of one cosine.
ATOLL_FN vec3 cosine_term(vec2 p, vec4 c)
{
    float t = c.x * p.x + c.y * p.y + c.w;
    float s = -c.z * sin(t);
    return vec3(c.z * cos(t), s * c.x, s * c.y);
}

// The reference scene's per-vertex random amplitude: a random value in [0, 1] on an integer lattice,
// from an integer hash of the lattice point and the seed (the same bits on every platform).
ATOLL_FN float lattice_random(int x, int y, uint seed)
{
    uint h = seed * 2654435769u ^ uint(x) * 2246822507u ^ uint(y) * 3266489909u;
    h = h ^ (h >> 16u);
    h = h * 2146121005u;
    h = h ^ (h >> 15u);
    h = h * 2221713035u;
    h = h ^ (h >> 16u);
    return float(h >> 8u) * (1.0f / 16777215.0f);
}

// (value, d/dx, d/dy) of the lattice values interpolated with the quintic fade, whose first
// derivative is continuous: at q in lattice units.
ATOLL_FN vec3 lattice_noise(vec2 q, uint seed)
{
    vec2 f0 = floor(q);
    int x = int(f0.x);
    int y = int(f0.y);
    vec2 f = q - f0;
    vec2 u = f * f * f * (f * (f * 6.0f - 15.0f) + 10.0f);
    vec2 du = 30.0f * f * f * (f * (f - 2.0f) + 1.0f);
    float a = lattice_random(x, y, seed);
    float b = lattice_random(x + 1, y, seed);
    float c = lattice_random(x, y + 1, seed);
    float d = lattice_random(x + 1, y + 1, seed);
    float v = a + (b - a) * u.x + (c - a) * u.y + (a - b - c + d) * u.x * u.y;
    float dx = (b - a + (a - b - c + d) * u.y) * du.x;
    float dy = (c - a + (a - b - c + d) * u.x) * du.y;
    return vec3(v, dx, dy);
}

// Blend of the two heights and gradients: (1 - t) m0 + t m1, each (h, dh/dx, dh/dz), scaled by
// the amplitude field g = (A, dA/dx, dA/dz). The gradient of A * blend is A * (blend of the
// gradients) + blend * grad A: exact, where the reference scene differenced neighbouring vertices.
ATOLL_FN vec3 blend_height(vec3 m0, vec3 m1, float t, vec3 g)
{
    vec3 m = mix(m0, m1, t);
    return vec3(g.x * m.x, g.x * m.y + m.x * g.y, g.x * m.z + m.x * g.z);
}

ATOLL_FN vec3 height_normal(vec3 hg)
{
    return safe_normalize(vec3(-hg.y, 1.0f, -hg.z), vec3(0.0f, 1.0f, 0.0f));
}

// The reference scene's normal: the four cardinal neighbours at spacing d on the height field.
ATOLL_FN vec3 height_normal_fd(float left, float right, float down, float up, float d)
{
    return safe_normalize(vec3(left - right, 2.0f * d, down - up), vec3(0.0f, 1.0f, 0.0f));
}

// ---- Shading terms ---------------------------------------------------------------------------

// Schlick's Fresnel reflectance for the cosine between normal and view (either side).
ATOLL_FN float water_fresnel(float cos_view, float f0)
{
    float c = 1.0f - saturate(abs(cos_view));
    float c2 = c * c;
    return f0 + (1.0f - f0) * c2 * c2 * c;
}

// A light's specular highlight on the water: GGX (Walter et al. 2007) with height-correlated
// Smith visibility and Schlick's Fresnel, times n.l: radiance reflected per unit of the light's.
// `roughness` is perceptual (alpha = roughness^2), at least 0.02 so the sun stays a finite peak.
// Zero on the unlit side; zero or opposite vectors fall back as blinn_phong's do.
ATOLL_FN float water_ggx_specular(vec3 normal, vec3 to_light, vec3 to_view, float roughness, float f0)
{
    vec3 n = safe_normalize(normal, vec3(0.0f, 1.0f, 0.0f));
    vec3 l = safe_normalize(to_light, n);
    vec3 v = safe_normalize(to_view, n);
    float nl = dot(n, l);
    float nv = dot(n, v);
    if (!(nl > 0.0f) || !(nv > 0.0f)) {
        return 0.0f;
    }
    vec3 h = safe_normalize(l + v, n);
    float nh = saturate(dot(n, h));
    float r = clamp(roughness, 0.02f, 1.0f);
    float a2 = r * r * r * r;
    float d = nh * nh * (a2 - 1.0f) + 1.0f;
    float distribution = a2 / (3.14159265f * d * d);
    float visibility = 0.5f / (nl * sqrt(nv * nv * (1.0f - a2) + a2) + nv * sqrt(nl * nl * (1.0f - a2) + a2));
    return distribution * visibility * water_fresnel(dot(v, h), f0) * nl;
}

#endif // WATER_MATH_GLSL

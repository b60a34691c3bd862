// Height-field normals and terrain shading, in the dual GLSL/C++ subset of common.glsl (whose
// rules apply here; include common.glsl first). Heights are world units; texel i of n sits at
// i * spacing. Row index grows towards +z, column index towards +x, y is up.
#ifndef ATOLL_HEIGHTFIELD_GLSL
#define ATOLL_HEIGHTFIELD_GLSL

const int HEIGHTFIELD_CROSS_PRODUCTS = 0; // the reference scene's four cross products, clamp-to-edge
const int HEIGHTFIELD_CENTRAL = 1;        // central differences, one-sided 2nd order at borders
const int HEIGHTFIELD_CENTRAL_CLAMP = 2;  // central differences, clamp-to-edge at borders
const int HEIGHTFIELD_ANALYTIC = 3;       // exact, from heightfield_analytic (the error reference)

// dh/dx at sample i of n from the samples i-2..i+2 (callers clamp the indices; samples past an
// edge are fetched but not used). Clamp-to-edge makes a border difference span one texel while
// dividing by two: it halves the slope there, so the default is the one-sided second-order
// formula (-3 f0 + 4 f1 - f2) / 2h, exact for quadratics like the central one inside.
ATOLL_FN float heightfield_slope(float fm2, float fm1, float f0, float fp1, float fp2, int i, int n,
                                 float spacing, int method)
{
    // A single sample, or a terrain of zero size, has no slope; never divide by zero.
    if (n < 2 || !(spacing > 0.0f)) {
        return 0.0f;
    }
    bool one_sided = method == HEIGHTFIELD_CENTRAL;
    if (i <= 0) {
        if (!one_sided) {
            return (fp1 - f0) / (2.0f * spacing);
        }
        return n == 2 ? (fp1 - f0) / spacing : (-3.0f * f0 + 4.0f * fp1 - fp2) / (2.0f * spacing);
    }
    if (i >= n - 1) {
        if (!one_sided) {
            return (f0 - fm1) / (2.0f * spacing);
        }
        return n == 2 ? (f0 - fm1) / spacing : (3.0f * f0 - 4.0f * fm1 + fm2) / (2.0f * spacing);
    }
    return (fp1 - fm1) / (2.0f * spacing);
}

// The index heightfield_slope should be given for a continuous sample position s in [0, n-1]
// (texel units; the fragment stage): the border rule where a sample one texel away would fall
// past the edge, the central rule elsewhere. Samples are then taken at s-2..s+2, clamped.
ATOLL_FN int heightfield_rule_index(float s, int n)
{
    if (s < 1.0f) {
        return 0;
    }
    if (s > float(n - 2)) {
        return n - 1;
    }
    return 1;
}

// Normal of h(x, z) from its gradient. Huge slopes (height scale 1e6) stay finite because
// safe_normalize scales by the largest component first; a non-finite slope gives straight up.
ATOLL_FN vec3 heightfield_normal(float dhdx, float dhdz)
{
    return safe_normalize(vec3(-dhdx, 1.0f, -dhdz), vec3(0.0f, 1.0f, 0.0f));
}

// The reference scene's method: tangents from the centre to the four neighbours (west, east,
// north = row above, south = row below; clamped at borders), the four cross products averaged.
ATOLL_FN vec3 heightfield_normal_cross_products(float h0, float hw, float he, float hn, float hs, float dx, float dz)
{
    vec3 e = vec3(dx, he - h0, 0.0f);
    vec3 w = vec3(-dx, hw - h0, 0.0f);
    vec3 n = vec3(0.0f, hn - h0, -dz);
    vec3 s = vec3(0.0f, hs - h0, dz);
    vec3 up = vec3(0.0f, 1.0f, 0.0f);
    vec3 sum = safe_normalize(cross(s, e), up) + safe_normalize(cross(e, n), up) +
               safe_normalize(cross(n, w), up) + safe_normalize(cross(w, s), up);
    return safe_normalize(sum, up);
}

// The analytic test field v(u, w) = 0.5 + 0.3 sin(2 pi (0.8 u + 0.1)) cos(2 pi 0.6 w) over the
// unit square (u along +x, w along +z), in [0.2, 0.8]: smooth, not periodic over the square, so
// the borders see slopes in every direction. Its exact normals are the sweep's reference.
const float HEIGHTFIELD_TWO_PI = 6.28318530717958648f;

ATOLL_FN float heightfield_analytic(vec2 uv)
{
    return 0.5f + 0.3f * sin(HEIGHTFIELD_TWO_PI * (0.8f * uv.x + 0.1f)) * cos(HEIGHTFIELD_TWO_PI * 0.6f * uv.y);
}

// Exact normal of heightfield_analytic * height_scale over a world_size square. A terrain of
// zero size has no slope (as in heightfield_slope), never a division by zero.
ATOLL_FN vec3 heightfield_analytic_normal(vec2 uv, float world_size, float height_scale)
{
    if (!(world_size > 0.0f)) {
        return vec3(0.0f, 1.0f, 0.0f);
    }
    float a = HEIGHTFIELD_TWO_PI * (0.8f * uv.x + 0.1f);
    float b = HEIGHTFIELD_TWO_PI * 0.6f * uv.y;
    float k = 0.3f * HEIGHTFIELD_TWO_PI * height_scale / world_size;
    return heightfield_normal(k * 0.8f * cos(a) * cos(b), -k * 0.6f * sin(a) * sin(b));
}

// Procedural albedo: sand below `sand_level` (a fraction of the height range), grass above,
// rock where the slope (1 - n.y) is steep. `blend` is the half-width of the transitions.
ATOLL_FN vec3 terrain_albedo(float height01, float slope, float sand_level, float blend)
{
    vec3 sand = vec3(0.76f, 0.68f, 0.46f);
    vec3 grass = vec3(0.22f, 0.42f, 0.13f);
    vec3 rock = vec3(0.40f, 0.37f, 0.34f);
    // smoothstep with equal edges is 0/0: keep the band at least a little wide.
    float b = max(blend, 1e-4f);
    vec3 c = mix(sand, grass, smoothstep(sand_level - b, sand_level + b, height01));
    return mix(c, rock, smoothstep(0.30f, 0.55f, slope));
}

// Lambert under one directional light plus a constant ambient. A zero normal or light
// direction counts as straight up, never NaN.
ATOLL_FN vec3 terrain_shade(vec3 albedo, vec3 normal, vec3 to_light, vec3 light_color, vec3 ambient)
{
    vec3 up = vec3(0.0f, 1.0f, 0.0f);
    float lambert = max(dot(safe_normalize(normal, up), safe_normalize(to_light, up)), 0.0f);
    return albedo * (ambient + light_color * lambert);
}

#endif // ATOLL_HEIGHTFIELD_GLSL

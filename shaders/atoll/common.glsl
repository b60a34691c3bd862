// Atoll shared math: this file compiles both as GLSL 4.50 (through #include expansion) and as
// C++ against GLM (through core/shader/glsl_cpp.hpp), so CPU tests check the GPU code itself.
//
// Rules for the dual-language subset (break one and one of the two compilers rejects the file
// or, worse, the two disagree):
//   * Float literals always carry the f suffix (1.0f): C++ would otherwise compute in double,
//     and GLSL 4.x accepts the suffix.
//   * No out/inout parameters (C++ has references instead), no swizzle assignment (GLM has no
//     swizzle lvalues), no array constructors (float[2](...) is not C++).
//   * Only built-ins that GLM also has: mix, clamp, pow, dot, length, normalize, max, min, step,
//     smoothstep, sqrt, abs, exp, log2, floor. Vector constructors such as vec3(1.0f) are fine.
//   * Every function is declared ATOLL_FN (empty in GLSL, `inline` in C++ so the header can be
//     included by several translation units).
//   * No #version, precision or #extension here: the including shader owns those.
//   * Namespace-scope constants are `const` (internal linkage in C++, compile-time in GLSL).
// NaN behaviour of min/max/clamp differs: GLM propagates a NaN first argument, GPUs may
// return the other operand. Functions below that promise robustness test with comparisons
// that are false for NaN instead of relying on either.
#ifndef ATOLL_COMMON_GLSL
#define ATOLL_COMMON_GLSL

#ifndef ATOLL_FN
#define ATOLL_FN
#endif

const float ATOLL_FLT_MAX = 3.402823466e+38f;
const float ATOLL_PI = 3.14159265358979f;

ATOLL_FN float saturate(float x)
{
    return clamp(x, 0.0f, 1.0f);
}

// Returns `fallback` for vectors shorter than 1e-20 and for NaN or infinite components.
ATOLL_FN vec3 safe_normalize(vec3 v, vec3 fallback)
{
    // Scaling by the largest component keeps length() from overflowing or underflowing. A NaN
    // or infinite component makes u NaN (inf/inf), which fails the first comparison.
    float m = max(max(abs(v.x), abs(v.y)), abs(v.z));
    vec3 u = v / max(m, 1e-30f);
    float lu = length(u);
    if (!(lu <= 2.0f) || !(lu * m >= 1e-20f)) {
        return fallback;
    }
    return u / lu;
}

// a / b, or `fallback` where b is zero or the quotient is not finite.
ATOLL_FN float safe_div(float a, float b, float fallback)
{
    if (b == 0.0f) {
        return fallback;
    }
    float q = a / b;
    return abs(q) <= ATOLL_FLT_MAX ? q : fallback;
}

// Exact piecewise sRGB encoding (IEC 61966-2-1); no clamping, negative input stays linear.
ATOLL_FN float linear_to_srgb(float c)
{
    return c <= 0.0031308f ? 12.92f * c : 1.055f * pow(c, 1.0f / 2.4f) - 0.055f;
}

ATOLL_FN vec3 linear_to_srgb(vec3 c)
{
    return vec3(linear_to_srgb(c.x), linear_to_srgb(c.y), linear_to_srgb(c.z));
}

// Sky colour for a view direction: horizon to zenith above (sharper with larger `sharpness`),
// a quick horizon to ground fade below. A zero direction counts as horizontal.
ATOLL_FN vec3 sky_gradient(vec3 dir, vec3 horizon, vec3 zenith, vec3 ground, float sharpness)
{
    vec3 d = safe_normalize(dir, vec3(0.0f, 0.0f, 1.0f));
    if (d.y >= 0.0f) {
        return mix(horizon, zenith, pow(saturate(d.y), 1.0f / max(sharpness, 1e-3f)));
    }
    return mix(horizon, ground, saturate(-d.y * 4.0f));
}

#endif // ATOLL_COMMON_GLSL

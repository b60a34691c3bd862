// Aerial perspective: how much of the sky's colour replaces an opaque surface's, written in the
// GLSL subset that also compiles as C++ (atoll/common.glsl's rules), so the CPU tests call the
// code the GPU runs. Needs atoll/common.glsl included first.
#ifndef SKY_HAZE_GLSL
#define SKY_HAZE_GLSL

// Optical depth along a ray of `dist` world units from height `eye_y`, direction with vertical
// component `dir_y` (unit ray), through haze of `density` per world unit at height 0 that falls
// off as exp(-falloff * height): density * integral of exp(-falloff * (eye_y + t * dir_y)) dt.
// falloff 0 is uniform haze, density * dist. Exponents are clamped to +-80 so a camera far below
// height 0 or a ray of 1e7 units gives Inf at worst (haze 1), never NaN; (1 - exp(-x)) / x goes
// to its limit 1 - x/2 near x = 0 instead of 0/0 on a horizontal ray.
ATOLL_FN float haze_optical_depth(float density, float falloff, float eye_y, float dir_y, float dist)
{
    float d = dist > 0.0f ? dist : 0.0f;
    if (!(falloff > 0.0f)) {
        return density * d;
    }
    float at_eye = exp(clamp(-falloff * eye_y, -80.0f, 80.0f));
    float x = clamp(falloff * dir_y * d, -80.0f, 80.0f);
    float path = abs(x) > 1e-4f ? (1.0f - exp(-x)) / x : 1.0f - 0.5f * x;
    return density * at_eye * d * path;
}

// Fraction of the sky's colour in the final pixel: 1 - exp(-optical depth), in [0, 1].
ATOLL_FN float haze_amount(float density, float falloff, float eye_y, float dir_y, float dist)
{
    float tau = haze_optical_depth(density, falloff, eye_y, dir_y, dist);
    return tau > 0.0f ? 1.0f - exp(-min(tau, 80.0f)) : 0.0f;
}

#endif // SKY_HAZE_GLSL

// The HDR output chain's math, in the dual GLSL/C++ subset of atoll/common.glsl (its rules
// apply), so CPU tests call the functions the GPU runs: exposure, a tone curve, then the sRGB
// transfer. Inputs are already finite and non-negative (tonemap.frag sanitises them), so the
// curves need no NaN handling of their own.
#ifndef ATOLL_TONEMAP_GLSL
#define ATOLL_TONEMAP_GLSL

#ifndef ATOLL_FN
#define ATOLL_FN
#endif

const int TONEMAP_NONE = 0;
const int TONEMAP_REINHARD = 1;
const int TONEMAP_ACES = 2;

// Manual exposure in stops: 2^ev.
ATOLL_FN vec3 tonemap_expose(vec3 c, float ev)
{
    return c * exp2(ev);
}

// Reinhard's global operator x / (1 + x): every finite input lands below 1.
ATOLL_FN vec3 tonemap_reinhard(vec3 c)
{
    return c / (vec3(1.0f) + c);
}

// Narkowicz's 2015 fit of the ACES reference rendering transform (RRT + ODT, sRGB), per
// channel, without its 0.6 pre-exposure (that belongs to exposure_ev). Saturates at 1 from
// about x = 10; for x up to 2^16 * 65504 the squares stay far below float's range.
ATOLL_FN vec3 tonemap_aces_fit(vec3 x)
{
    vec3 n = x * (2.51f * x + vec3(0.03f));
    vec3 d = x * (2.43f * x + vec3(0.59f)) + vec3(0.14f);
    return clamp(n / d, vec3(0.0f), vec3(1.0f));
}

// Exposure, curve, then the sRGB transfer: a display-referred value in [0, 1] ready for 8 bits.
// `none` clips at 1, which is what a display without a curve shows.
ATOLL_FN vec3 tonemap_display(vec3 hdr, float ev, int curve)
{
    vec3 c = tonemap_expose(hdr, ev);
    if (curve == TONEMAP_REINHARD) {
        c = tonemap_reinhard(c);
    } else if (curve == TONEMAP_ACES) {
        c = tonemap_aces_fit(c);
    }
    return linear_to_srgb(clamp(c, vec3(0.0f), vec3(1.0f)));
}

#endif // ATOLL_TONEMAP_GLSL

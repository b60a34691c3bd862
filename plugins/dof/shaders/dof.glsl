// Depth of field's math, in the dual GLSL/C++ subset of atoll/common.glsl (its rules apply),
// so CPU tests call what the GPU runs: linear depth, the thin-lens circle of confusion, the
// depth blend factor and the Gaussian's weights and radius.
#ifndef ATOLL_DOF_GLSL
#define ATOLL_DOF_GLSL

#ifndef ATOLL_FN
#define ATOLL_FN
#endif

// Taps on each side of the centre at most; a wider Gaussian spreads them with a stride.
const int DOF_MAX_TAPS = 64;

// Distance along the view axis of a window depth d in [0, 1] (a GL perspective projection with
// near n and far f): n at d = 0, f at d = 1 (the sky). Written as n f / (f (1 - d) + d n)
// rather than through NDC: 1 - d is exact near the far plane, so a near/far ratio of 1e7
// still puts the sky at f instead of cancelling f + n against f - n; the answer stays in [n, f].
ATOLL_FN float dof_linear_depth(float d, float n, float f)
{
    float w = clamp(d, 0.0f, 1.0f);
    float den = f * (1.0f - w) + w * n;
    if (den <= n) {
        return f; // n f / n can round below f
    }
    return min(n * f / den, f);
}

// Thin-lens circle of confusion, as a diameter in pixels, of a point at distance z when the
// lens of aperture diameter `aperture` and focal length `focal` (metres) is focused at `focus`:
// A f |z - z_f| / (z (z_f - f)) on a sensor of height 2 f tan(fov/2) that spans `height`
// pixels. A lens focused at or inside its focal length images nothing sharply (the image
// plane is at infinity): the answer is `max_coc`, the largest blur the pass draws.
ATOLL_FN float dof_coc_pixels(float z, float focus, float aperture, float focal, float tan_half_fov, float height,
                              float max_coc)
{
    if (aperture <= 0.0f) {
        return 0.0f;
    }
    float lens = focus - focal;
    if (!(lens > 0.0f) || !(z > 0.0f)) {
        return max_coc;
    }
    float coc = aperture * abs(z - focus) / (z * lens) * height / (2.0f * tan_half_fov);
    return coc < max_coc ? coc : max_coc; // also catches +Inf
}

// A Gaussian with the second moment of a uniform disc of diameter D has sigma D / 4.
ATOLL_FN float dof_sigma_of_coc(float coc)
{
    return 0.25f * coc;
}

// The reference scene's blend: t = clamp(|focus - depth| * scale, 0, 1) on window depths (z/w).
ATOLL_FN float dof_seed_blend(float focus_depth, float depth, float scale)
{
    return clamp(abs(focus_depth - depth) * scale, 0.0f, 1.0f);
}

// Taps each side of a Gaussian of that sigma: about 3 sigma; 0 (the centre alone, an exact
// copy) below a hundredth of a pixel, where the weights tend to a delta.
ATOLL_FN int dof_radius(float sigma)
{
    if (!(sigma >= 0.01f)) {
        return 0;
    }
    return int(ceil(3.0f * min(sigma, 1.0e6f)));
}

// Unnormalised weight of the tap `offset` pixels from the centre; the passes divide by the sum
// of the weights they use, so the weights sum to 1 whatever taps a mask leaves out.
ATOLL_FN float dof_weight(float offset, float sigma)
{
    if (!(sigma >= 0.01f)) {
        return offset == 0.0f ? 1.0f : 0.0f;
    }
    return exp(-0.5f * offset * offset / (sigma * sigma));
}

// Whether a tap of blur `tap_sigma` (pixels) at depth `tap_z` may add to a centre at depth
// `centre_z` `distance` pixels away: what is behind the centre (or level with it) always may,
// what is in front only when its own blur reaches the centre. So a sharp foreground edge does
// not bleed over the blurred background behind it, while a blurred foreground still spreads
// over what lies behind, as a real lens shows it.
ATOLL_FN float dof_tap_mask(float centre_z, float tap_z, float tap_sigma, float distance)
{
    if (tap_z >= centre_z * 0.98f) {
        return 1.0f;
    }
    return clamp(3.0f * tap_sigma - distance + 1.0f, 0.0f, 1.0f);
}

// The autofocus: the focus distance `focus` eased towards the measured `target` over `dt`
// seconds with time constant `tau`, exponentially: the distance left shrinks by exp(-dt / tau)
// whatever the frame rate (two steps of dt / 2 land where one of dt does). tau <= 0 (or NaN)
// and a step back in time jump to the target.
ATOLL_FN float dof_focus_ease(float focus, float target, float dt, float tau)
{
    if (!(tau > 0.0f) || !(dt >= 0.0f)) {
        return target;
    }
    return target + (focus - target) * exp(-dt / tau);
}

#endif // ATOLL_DOF_GLSL

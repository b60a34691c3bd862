// Atoll tessellation policy: the factors a tessellation control stage gives a quad patch, from
// the policy the tessellation plugin publishes ("tessellation.policy", see
// sdk/include/atoll/tessellation.hpp). Dual-compiled as GLSL and as C++ (the subset rules at the
// top of common.glsl), so CPU tests check the exact code the GPU runs.
//
// Crack-free by construction: an edge's factor depends only on its two endpoints, through
// symmetric expressions (a + b, length(a - b)), so the two patches that share an edge compute
// the same bits in either order. Every factor is at least 1 (NaN, zero, negative and infinite
// levels included): a factor <= 0 or NaN would make the primitive generator silently discard
// the whole patch and open a hole. Culling is the caller's explicit choice (outer level 0 for a
// patch outside the view, atoll_tess_outside_frustum), never an accident of the arithmetic.
#ifndef ATOLL_TESSELLATION_GLSL
#define ATOLL_TESSELLATION_GLSL

// Needs atoll/common.glsl included first, like the other files of the library.

// Metrics (AtollTessellationPolicy.header.y).
const uint ATOLL_TESS_UNIFORM = 0u;  // every factor is the maximum level (the reference)
const uint ATOLL_TESS_DISTANCE = 1u; // the reference scene's: s = (far - d) / (far - near), level min..max
const uint ATOLL_TESS_SCREEN = 2u;   // projected edge length / target pixels per segment
const uint ATOLL_TESS_DEVIATION = 3u; // chord-to-surface distance under target pixels, from the surface's curvature

// Partition modes (header.z), in the order of GLSL's spacing qualifiers.
const uint ATOLL_TESS_INTEGER = 0u;        // equal_spacing
const uint ATOLL_TESS_FRACTIONAL_EVEN = 1u; // fractional_even_spacing
const uint ATOLL_TESS_FRACTIONAL_ODD = 2u;  // fractional_odd_spacing

// The policy as the std140 uniform block (and the C++ struct) holds it: 80 bytes.
struct AtollTessellationPolicy {
    uvec4 header;   // x layout version, y metric, z partition, w reserved (0)
    vec4 levels;    // x min level (>= 1), y max level (<= the GL's GL_MAX_TESS_GEN_LEVEL), z that GL limit, w 0
    vec4 distance;  // x near, y far (distance metric), zw 0
    vec4 screen;    // x target pixels per segment, y focal length in pixels, zw viewport width, height
    vec4 eye;       // xyz: the camera the factors are for (the main view, in every phase), w 0
};

// `level` limited to [lo, hi], with lo raised to 1 and hi to lo. NaN, negative and zero levels
// answer lo, +Inf answers hi; written with comparisons that are false for NaN because min/max/
// clamp treat NaN differently on GLM and on GPUs (common.glsl).
ATOLL_FN float atoll_tess_limit(float level, float lo, float hi)
{
    float bottom = lo >= 1.0f ? lo : 1.0f;
    float top = hi >= bottom ? hi : bottom;
    if (!(level >= bottom)) {
        return bottom;
    }
    return level < top ? level : top;
}

// The reference scene's ramp, 1 at `near` and closer, 0 at `far` and beyond. Its denominator is guarded:
// when far <= near (equal, or given in the wrong order) there is no ramp, and the answer steps
// from 1 to 0 at `near` instead of 0/0 or a negative ramp. A NaN distance answers 0.
ATOLL_FN float atoll_tess_distance_ramp(float d, float near_d, float far_d)
{
    float span = far_d - near_d;
    if (!(span > 0.0f)) {
        return d <= near_d ? 1.0f : 0.0f;
    }
    float s = (far_d - d) / span;
    return s > 0.0f ? (s < 1.0f ? s : 1.0f) : 0.0f;
}

// Distance metric at world point p: min + s * (max - min).
ATOLL_FN float atoll_tess_distance_level(AtollTessellationPolicy p, vec3 point)
{
    float d = length(point - vec3(p.eye));
    float s = atoll_tess_distance_ramp(d, p.distance.x, p.distance.y);
    return p.levels.x + (p.levels.y - p.levels.x) * s;
}

// Screen metric for the segment a-b: the projected diameter of the sphere around it (length *
// focal / distance, rotation-invariant and finite behind the camera, unlike projecting the two
// endpoints), over the target size of one segment in pixels. A camera on the segment gives the
// maximum level, a zero-length segment the minimum.
ATOLL_FN float atoll_tess_screen_level(AtollTessellationPolicy p, vec3 a, vec3 b)
{
    vec3 mid = (a + b) * 0.5f;
    float len = length(a - b);
    float d = length(mid - vec3(p.eye));
    float target = p.screen.x > 1e-6f ? p.screen.x : 1e-6f;
    if (!(d > 1e-6f)) {
        return len > 0.0f ? p.levels.y : p.levels.x;
    }
    return len * (p.screen.y / d) / target;
}

// Deviation metric for the segment a-b of a surface whose curvature is at most `curvature`
// (1 / world units): n segments of a curve of curvature k leave chords k (L/n)^2 / 8 from it,
// which projects to k (L/n)^2 f / (8 d) pixels; keeping that under the target gives
// n = L sqrt(k f / (8 d target)) = sqrt(P L k / (8 target)) with P the projected length.
// Segments per unit length then fall as 1/sqrt(d), not 1/d as the screen metric's do: near
// segments are no longer over-refined nor far ones under-refined for the same image error. A
// flat surface (k = 0) needs level 1. An unknown curvature (< 0 or NaN) falls back to the
// screen metric.
ATOLL_FN float atoll_tess_deviation_level(AtollTessellationPolicy p, vec3 a, vec3 b, float curvature)
{
    if (!(curvature >= 0.0f)) {
        return atoll_tess_screen_level(p, a, b);
    }
    float len = length(a - b);
    float projected = atoll_tess_screen_level(p, a, b) * (p.screen.x > 1e-6f ? p.screen.x : 1e-6f);
    float target = p.screen.x > 1e-6f ? p.screen.x : 1e-6f;
    float k = curvature < 1e30f ? curvature : 1e30f;
    float squared = projected * len * k / (8.0f * target);
    return squared > 0.0f ? sqrt(squared) : 0.0f;
}

// The factor of the edge from a to b of a surface of curvature at most `curvature` (only the
// deviation metric reads it; < 0 = unknown); equal for (a, b) and (b, a).
ATOLL_FN float atoll_tess_surface_edge_level(AtollTessellationPolicy p, vec3 a, vec3 b, float curvature)
{
    float level = p.levels.y;
    if (p.header.y == ATOLL_TESS_DISTANCE) {
        level = atoll_tess_distance_level(p, (a + b) * 0.5f);
    } else if (p.header.y == ATOLL_TESS_SCREEN) {
        level = atoll_tess_screen_level(p, a, b);
    } else if (p.header.y == ATOLL_TESS_DEVIATION) {
        level = atoll_tess_deviation_level(p, a, b, curvature);
    }
    return atoll_tess_limit(level, p.levels.x, p.levels.y);
}

// The same for a surface of unknown curvature (the deviation metric acts as the screen one).
ATOLL_FN float atoll_tess_edge_level(AtollTessellationPolicy p, vec3 a, vec3 b)
{
    return atoll_tess_surface_edge_level(p, a, b, -1.0f);
}

// An inside factor of a patch, from the patch alone: the distance metric at its centre (the
// reference scene's), else the larger of the two outer factors of the edges parallel to that direction,
// so the interior is never coarser than its boundary.
ATOLL_FN float atoll_tess_inside_level(AtollTessellationPolicy p, vec3 center, float edge_a, float edge_b)
{
    float level = edge_a > edge_b ? edge_a : edge_b;
    if (p.header.y == ATOLL_TESS_DISTANCE) {
        level = atoll_tess_distance_level(p, center);
    } else if (p.header.y == ATOLL_TESS_UNIFORM) {
        level = p.levels.y;
    }
    return atoll_tess_limit(level, p.levels.x, p.levels.y);
}

// True when the world box [lo, hi] lies entirely outside one plane of the clip volume of
// `view_projection` (Gribb-Hartmann: all eight corners beyond the same plane). Conservative:
// a box that straddles planes counts as inside. For control-stage culling (outer level 0).
ATOLL_FN bool atoll_tess_outside_frustum(mat4 view_projection, vec3 lo, vec3 hi)
{
    int left = 0;
    int right = 0;
    int below = 0;
    int above = 0;
    int before = 0;
    int beyond = 0;
    for (int k = 0; k < 8; ++k) {
        vec3 c = vec3((k & 1) != 0 ? hi.x : lo.x, (k & 2) != 0 ? hi.y : lo.y, (k & 4) != 0 ? hi.z : lo.z);
        vec4 q = view_projection * vec4(c, 1.0f);
        left += q.x < -q.w ? 1 : 0;
        right += q.x > q.w ? 1 : 0;
        below += q.y < -q.w ? 1 : 0;
        above += q.y > q.w ? 1 : 0;
        before += q.z < -q.w ? 1 : 0;
        beyond += q.z > q.w ? 1 : 0;
    }
    return left == 8 || right == 8 || below == 8 || above == 8 || before == 8 || beyond == 8;
}

#endif // ATOLL_TESSELLATION_GLSL

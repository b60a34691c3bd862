// The shared lighting GLSL compiled as C++: the seed's formulas on the inputs that break them.
#include "atoll/lighting.hpp"
#include "clusters.hpp"
#include "shadow_fit.hpp"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <limits>

using namespace atl::glsl;

namespace {
bool finite(vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite(vec2 v) { return std::isfinite(v.x) && std::isfinite(v.y); }
const float k_nan = std::numeric_limits<float>::quiet_NaN();
const float k_inf = std::numeric_limits<float>::infinity();

AtollLight light(float type, vec3 pos, vec3 dir) {
    AtollLight l{};
    l.position_type = vec4(pos, type);
    l.direction_range = vec4(dir, 0.0f);
    l.color_intensity = vec4(1.0f, 1.0f, 1.0f, 1.0f);
    l.attenuation = vec4(0.5f, 0.125f, 0.0f, 0.25f);
    l.cone_shadow = vec4(std::cos(0.3f), std::cos(0.5f), -1.0f, 32.0f);
    l.shadow_params = vec4(0.0f, 0.0f, 0.0f, 1.0f);
    l.shadow_matrix = mat4(1.0f);
    return l;
}
} // namespace

TEST(LightingMathTest, AttenuationIsTheSeedFormulaAndGuarded) {
    EXPECT_FLOAT_EQ(light_attenuation(4.0f, vec3(0.5f, 0.125f, 0.0f)), 1.0f / (0.5f + 0.5f));
    EXPECT_FLOAT_EQ(light_attenuation(0.0f, vec3(0.5f, 0.125f, 0.0f)), 2.0f);          // the seed's default at d = 0
    EXPECT_EQ(light_attenuation(3.0f, vec3(0.0f)), 1.0f);                              // all zero: no falloff, not 1/0
    EXPECT_EQ(light_attenuation(0.0f, vec3(0.0f, 1.0f, 1.0f)), ATOLL_MAX_ATTENUATION); // light on the surface
    for (float d : {0.0f, 1e-30f, 1.0f, 1e20f, k_inf, k_nan, -5.0f})
        for (vec3 c : {vec3(0.0f), vec3(0.5f, 0.125f, 0.0f), vec3(0.0f, 0.0f, 1e6f), vec3(k_nan), vec3(-1.0f)}) {
            const float a = light_attenuation(d, c);
            EXPECT_TRUE(a >= 0.0f && a <= ATOLL_MAX_ATTENUATION) << d << " " << c.x << " -> " << a;
        }
}

TEST(LightingMathTest, SpotConeEdgesAreDefined) {
    const vec3 down(0.0f, -1.0f, 0.0f);
    EXPECT_EQ(spot_factor(down, down, 1.0f, 1.0f), 1.0f); // 0 degrees: only the axis
    EXPECT_EQ(spot_factor(vec3(0.1f, -1.0f, 0.0f), down, 1.0f, 1.0f), 0.0f);
    EXPECT_EQ(spot_factor(vec3(0.0f, 1.0f, 0.0f), down, -1.0f, -1.0f), 1.0f); // 180: everything
    EXPECT_EQ(spot_factor(vec3(1.0f, 0.0f, 0.0f), down, -1.0f, -1.0f), 1.0f);
    EXPECT_FLOAT_EQ(spot_factor(down, down, 0.9f, 0.8f), 1.0f);
    EXPECT_EQ(spot_factor(vec3(1.0f, 0.0f, 0.0f), down, 0.9f, 0.8f), 0.0f);
    const float mid =
        spot_factor(normalize(vec3(std::sin(0.6f), -std::cos(0.6f), 0.0f)), down, std::cos(0.5f), std::cos(0.7f));
    EXPECT_GT(mid, 0.0f);
    EXPECT_LT(mid, 1.0f);
    EXPECT_EQ(spot_factor(vec3(0.0f), vec3(0.0f), 0.9f, 0.8f), 1.0f); // zero vectors fall back to the axis
    EXPECT_EQ(spot_factor(down, down, 0.5f, 0.9f), 1.0f);             // inner wider than outer: hard edge
}

TEST(LightingMathTest, BlinnPhongExtremes) {
    const vec3 n(0.0f, 1.0f, 0.0f), l = normalize(vec3(1.0f, 1.0f, 0.0f));
    const vec2 flat = blinn_phong(n, l, vec3(0.0f, 1.0f, 0.0f), 0.0f);
    EXPECT_FLOAT_EQ(flat.y, 1.0f); // power 0: a flat lobe, never pow(0, 0)
    EXPECT_FLOAT_EQ(flat.x, l.y);
    const vec2 needle = blinn_phong(n, l, vec3(0.0f, 1.0f, 0.0f), 1e4f);
    EXPECT_EQ(needle.y, 0.0f);                                        // off-peak underflows cleanly
    EXPECT_FLOAT_EQ(blinn_phong(n, l, reflect(-l, n), 1e4f).y, 1.0f); // on the peak
    EXPECT_FLOAT_EQ(blinn_phong(n, n, n, 1e4f).y, 1.0f);              // view == light direction
    EXPECT_EQ(blinn_phong(n, -n, n, 32.0f), vec2(0.0f));              // unlit side: nothing
    const vec2 opposite = blinn_phong(n, l, -l, 32.0f);               // half vector 0
    EXPECT_TRUE(finite(opposite));
    for (vec3 bad : {vec3(0.0f), vec3(k_nan), vec3(k_inf, 0.0f, 0.0f), vec3(1e-30f)})
        for (float s : {0.0f, 1.0f, 1e4f, k_nan, -3.0f}) {
            EXPECT_TRUE(finite(blinn_phong(bad, l, n, s)));
            EXPECT_TRUE(finite(blinn_phong(n, bad, n, s)));
            EXPECT_TRUE(finite(blinn_phong(n, l, bad, s)));
        }
}

TEST(LightingMathTest, ShadowCompareAndNormalOffset) {
    EXPECT_EQ(shadow_compare(0.5f, 0.5f, 0.0f), 1.0f);
    EXPECT_EQ(shadow_compare(0.51f, 0.5f, 0.0f), 0.0f);
    EXPECT_EQ(shadow_compare(0.51f, 0.5f, 0.02f), 1.0f);
    const vec3 n(0.0f, 1.0f, 0.0f);
    EXPECT_EQ(shadow_offset_position(vec3(1.0f), n, n, 0.5f), vec3(1.0f)); // light overhead: no offset
    EXPECT_FLOAT_EQ(shadow_offset_position(vec3(0.0f), n, vec3(1.0f, 0.0f, 0.0f), 0.5f).y, 0.5f); // grazing
    EXPECT_TRUE(finite(shadow_offset_position(vec3(0.0f), vec3(0.0f), vec3(0.0f), 1.0f)));
}

TEST(LightingMathTest, ContributionIsFiniteForEveryDegenerateLight) {
    const vec3 p(0.0f), n(0.0f, 1.0f, 0.0f), v(0.0f, 1.0f, 1.0f), albedo(0.5f);
    std::vector<AtollLight> lights = {
        light(ATOLL_LIGHT_DIRECTIONAL, vec3(0.0f), vec3(0.0f)),              // zero direction
        light(ATOLL_LIGHT_DIRECTIONAL, vec3(0.0f), vec3(0.0f, 1.0f, -1.0f)), // light == view direction
        light(ATOLL_LIGHT_POINT, p, vec3(0.0f)),                             // light on the surface
        light(ATOLL_LIGHT_SPOT, vec3(0.0f, 2.0f, 0.0f), vec3(0.0f)),         // zero spot axis
        light(ATOLL_LIGHT_SPOT, p, vec3(0.0f, -1.0f, 0.0f)),                 // spot on the surface
    };
    AtollLight zero = light(ATOLL_LIGHT_POINT, p, vec3(0.0f));
    zero.attenuation = vec4(0.0f);
    zero.color_intensity = vec4(0.0f);
    lights.push_back(zero);
    AtollLight wide = light(ATOLL_LIGHT_SPOT, vec3(0.0f, 1.0f, 0.0f), vec3(0.0f, 1.0f, 0.0f));
    wide.cone_shadow = vec4(-1.0f, -1.0f, -1.0f, 1e4f);
    lights.push_back(wide);
    for (size_t k = 0; k < lights.size(); ++k) {
        const vec3 c = light_contribution(lights[k], p, n, v, albedo, 1.0f);
        EXPECT_TRUE(finite(c)) << "light " << k;
        EXPECT_TRUE(c.x >= 0.0f && c.x <= 64.0f * ATOLL_MAX_ATTENUATION * 2.0f) << "light " << k << ": " << c.x;
    }
    // The 180-degree spot pointing away still lights the floor below it; zero colour adds 0.
    EXPECT_GT(light_contribution(wide, p, n, v, albedo, 1.0f).x, 0.0f);
    EXPECT_EQ(light_contribution(zero, p, n, v, albedo, 1.0f), vec3(0.0f));
    // A zero directional vector is "straight down": full Lambert on a floor.
    EXPECT_FLOAT_EQ(light_vector(lights[0], p).y, 1.0f);
}

// light_incidence is the part of light_contribution before the surface: a directional light
// arrives whole from the opposite of its direction, a point light by its falloff, a spot not at
// all outside its outer cone; and light_contribution is Blinn-Phong over exactly that.
TEST(LightingMathTest, IncidenceIsTheLightBeforeTheSurface) {
    const vec3 p(1.0f, 0.0f, 2.0f), n(0.0f, 1.0f, 0.0f), v(0.0f, 1.0f, 1.0f), albedo(0.5f);
    const vec4 sun = light_incidence(light(ATOLL_LIGHT_DIRECTIONAL, vec3(9.0f), vec3(0.0f, -2.0f, 0.0f)), p);
    EXPECT_EQ(sun, vec4(0.0f, 1.0f, 0.0f, 1.0f));
    const AtollLight point = light(ATOLL_LIGHT_POINT, p + vec3(0.0f, 4.0f, 0.0f), vec3(0.0f));
    EXPECT_EQ(light_incidence(point, p), vec4(0.0f, 1.0f, 0.0f, 1.0f / (0.5f + 0.125f * 4.0f)));
    const AtollLight spot = light(ATOLL_LIGHT_SPOT, p + vec3(0.0f, 4.0f, 0.0f), vec3(1.0f, 0.0f, 0.0f));
    EXPECT_EQ(light_incidence(spot, p).w, 0.0f) << "90 degrees off a 0.5 rad cone";
    for (const AtollLight &l : {point, light(ATOLL_LIGHT_SPOT, p + vec3(0.0f, 4.0f, 0.0f), vec3(0.0f, -1.0f, 0.0f))}) {
        const vec4 in = light_incidence(l, p);
        const vec2 bp = blinn_phong(n, vec3(in), v, l.cone_shadow.w);
        const vec3 expected = vec3(l.color_intensity) * (in.w * 0.5f) * (albedo * bp.x + vec3(l.attenuation.w * bp.y));
        EXPECT_EQ(light_contribution(l, p, n, v, albedo, 0.5f), expected);
    }
}

// shadow_fit=scene_bounds: every corner of the casters' box lands inside the light's clip volume,
// and the volume is tight (each of its six faces within the padding of some corner), for random
// boxes and directions including straight down, grazing, and a flat box (a ground plane).
TEST(LightingMathTest, FittedShadowVolumeHoldsTheBoxTightly) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::vector<vec3> dirs = {vec3(0, -1, 0), vec3(0, 0, 0), vec3(1, -0.1f, 0), vec3(0.5f, -0.55f, 0.65f)};
    for (int k = 0; k < 40; ++k) dirs.push_back(vec3(u(rng), u(rng), u(rng)));
    for (size_t k = 0; k < dirs.size(); ++k) {
        const vec3 c(u(rng) * 50, u(rng) * 10, u(rng) * 50);
        vec3 half(std::abs(u(rng)) * 30 + 0.1f, std::abs(u(rng)) * 8 + 0.1f, std::abs(u(rng)) * 30 + 0.1f);
        if (k % 5 == 0) half.y = 0; // flat
        const auto v = atl::lighting::fit_directional(dirs[k], c - half, c + half);
        ASSERT_GT(v.far_plane, v.near_plane);
        vec3 lo(1e9f), hi(-1e9f);
        for (int i = 0; i < 8; ++i) {
            const vec3 corner = c + half * vec3((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1);
            const vec4 p = v.projection * v.view * vec4(corner, 1.0f);
            const vec3 ndc = vec3(p) / p.w;
            for (int a = 0; a < 3; ++a) {
                EXPECT_GE(ndc[a], -1.0f) << "dir " << k << " corner " << i << " axis " << a;
                EXPECT_LE(ndc[a], 1.0f) << "dir " << k << " corner " << i << " axis " << a;
            }
            lo = min(lo, ndc), hi = max(hi, ndc);
        }
        // Tight: per axis the window exceeds the corners' spread by the padding alone.
        const float pad = 1e-3f * std::max(length(half), 1e-3f);
        const float window[3] = {2.0f / v.projection[0][0], 2.0f / v.projection[1][1], -2.0f / v.projection[2][2]};
        for (int a = 0; a < 3; ++a) {
            const float slack = (2.0f - (hi[a] - lo[a])) * window[a] / 2.0f; // world units
            EXPECT_LE(slack, 2.0f * pad * 1.01f + 1e-4f) << "dir " << k << " axis " << a << ": not tight";
        }
    }
}

// Snapped to the map's texels: for the same random boxes and directions the snapped volume still
// holds the box (within a window at most 2^(1/8) and one texel wider than the tight one), and as
// the box slides by less than a texel, step by step in every direction, a point fixed in the
// world keeps its position within its texel (the grid is aligned: the window moved by whole
// texels) and the texel size stays; without snapping the same slide moves the grid.
TEST(LightingMathTest, SnappedShadowVolumeKeepsTheTexelGridInPlace) {
    constexpr uint32_t n = 2048;
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::vector<vec3> dirs = {vec3(0, -1, 0), vec3(1, -0.1f, 0), vec3(0.5f, -0.55f, 0.65f)};
    for (int k = 0; k < 12; ++k) dirs.push_back(vec3(u(rng), u(rng), u(rng)));
    // Where a world point falls in the map, in texels.
    auto texel_of = [](const atl::lighting::LightVolume &v, vec3 p) {
        const vec4 c = v.projection * v.view * vec4(p, 1.0f);
        return (vec2(c) / c.w * 0.5f + 0.5f) * float(n);
    };
    auto texel_size = [](const atl::lighting::LightVolume &v) { return 2.0f / v.projection[0][0] / float(n); };
    for (size_t k = 0; k < dirs.size(); ++k) {
        const vec3 c(u(rng) * 50, u(rng) * 10, u(rng) * 50);
        const vec3 half(std::abs(u(rng)) * 30 + 1.0f, std::abs(u(rng)) * 8 + 0.1f, std::abs(u(rng)) * 30 + 1.0f);
        const auto tight = atl::lighting::fit_directional(dirs[k], c - half, c + half);
        const auto snapped = atl::lighting::fit_directional(dirs[k], c - half, c + half, n);
        ASSERT_GT(snapped.far_plane, snapped.near_plane);
        const float size = texel_size(snapped);
        EXPECT_NEAR(2.0f / snapped.projection[1][1] / float(n), size, 1e-6f * size) << "square texels";
        const float tight_side = std::max(2.0f / tight.projection[0][0], 2.0f / tight.projection[1][1]);
        EXPECT_LE(size * n, tight_side * 1.0906f + 2.0f * size) << "dir " << k;
        for (int i = 0; i < 8; ++i) {
            const vec3 corner = c + half * vec3((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1);
            const vec4 p = snapped.projection * snapped.view * vec4(corner, 1.0f);
            for (int a = 0; a < 3; ++a) {
                EXPECT_GE(p[a] / p.w, -1.0f) << "dir " << k << " corner " << i << " axis " << a;
                EXPECT_LE(p[a] / p.w, 1.0f) << "dir " << k << " corner " << i << " axis " << a;
            }
        }
        const vec3 fixed = c + 0.3f * half; // a point of the world, say a shadow's edge
        const vec2 at = texel_of(snapped, fixed);
        float unsnapped_drift = 0;
        for (int step = 1; step <= 8; ++step) {
            const vec3 slide = 0.9f * size * vec3(u(rng), u(rng), u(rng)) * (float(step) / 8.0f);
            const auto moved = atl::lighting::fit_directional(dirs[k], c - half + slide, c + half + slide, n);
            EXPECT_EQ(texel_size(moved), size) << "dir " << k << " step " << step;
            const vec2 offset = texel_of(moved, fixed) - at;
            for (int a = 0; a < 2; ++a)
                EXPECT_NEAR(offset[a], std::round(offset[a]), 2e-3f)
                    << "dir " << k << " step " << step << ": the grid moved by a part of a texel";
            const auto loose = atl::lighting::fit_directional(dirs[k], c - half + slide, c + half + slide);
            const vec2 drift = texel_of(loose, fixed) - texel_of(tight, fixed);
            unsnapped_drift = std::max(
                {unsnapped_drift, std::abs(drift.x - std::round(drift.x)), std::abs(drift.y - std::round(drift.y))});
        }
        EXPECT_GT(unsnapped_drift, 0.05f) << "dir " << k << ": without snapping the grid slides with the box";
    }
}

// A ranged light fades to exactly 0 at its range and keeps the seed's falloff near the light;
// range 0 (and NaN or negative) is unlimited.
TEST(LightingMathTest, RangeWindowEndsAtTheRange) {
    EXPECT_EQ(range_window(0.0f, 5.0f), 1.0f);
    EXPECT_NEAR(range_window(2.0f, 5.0f), 0.9494f, 1e-4f); // (1 - 0.4^4)^2: near the light the seed's falloff rules
    EXPECT_EQ(range_window(5.0f, 5.0f), 0.0f);
    EXPECT_EQ(range_window(50.0f, 5.0f), 0.0f);
    for (float r : {0.0f, -1.0f, k_nan}) EXPECT_EQ(range_window(123.0f, r), 1.0f) << r;
    float previous = 1.0f;
    for (float d = 0.0f; d <= 6.0f; d += 0.01f) {
        const float w = range_window(d, 5.0f);
        EXPECT_LE(w, previous) << d;
        previous = w;
    }
    AtollLight l = light(ATOLL_LIGHT_POINT, vec3(0.0f, 3.0f, 0.0f), vec3(0.0f));
    l.direction_range.w = 2.0f;
    EXPECT_EQ(light_contribution(l, vec3(0.0f), vec3(0.0f, 1.0f, 0.0f), vec3(0.0f, 1.0f, 0.0f), vec3(1.0f), 1.0f),
              vec3(0.0f)); // 3 units away, range 2
    l.direction_range.w = 4.0f;
    EXPECT_GT(light_contribution(l, vec3(0.0f), vec3(0.0f, 1.0f, 0.0f), vec3(0.0f, 1.0f, 0.0f), vec3(1.0f), 1.0f).x,
              0.0f);
}

namespace {
// For random points in random lights' spheres inside the view, the cell the shader computes
// (cluster_index, the GPU's code) must list the light; and the lists must cull (not every cell
// lists every light). Returns the fraction of (cell, light) bits set.
double check_clusters(const mat4 &view, const mat4 &projection, float near_plane, float far_plane, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::vector<atl::lighting::Sphere> lights;
    for (int i = 0; i < 100; ++i)
        lights.push_back({vec3(40.0f * u(rng), 10.0f * u(rng), 40.0f * u(rng)), 0.5f + 6.0f * (u(rng) + 1.0f)});
    const auto h = atl::lighting::cluster_header(view, projection, near_plane, far_plane, uint32_t(lights.size()));
    EXPECT_EQ(h.dims[3], 4u); // 100 lights: 4 words a cell
    const auto mask = atl::lighting::assign_clusters(h, view, projection, lights);
    const mat4 vp = projection * view;
    const vec4 dims(float(h.dims[0]), float(h.dims[1]), float(h.dims[2]), float(h.dims[3]));
    const vec4 depth_row(h.view_depth[0], h.view_depth[1], h.view_depth[2], h.view_depth[3]);
    const vec4 slicing(h.slicing[0], h.slicing[1], 0.0f, 0.0f);
    size_t checked = 0;
    for (size_t i = 0; i < lights.size(); ++i)
        for (int k = 0; k < 2000; ++k) {
            // Just inside the sphere's surface, where a light is most easily left out.
            const vec3 p = lights[i].center + lights[i].radius * 0.999f *
                                                  safe_normalize(vec3(u(rng), u(rng), u(rng)), vec3(0.0f, 1.0f, 0.0f));
            const vec4 clip = vp * vec4(p, 1.0f);
            if (!(clip.w > 0.0f) || std::abs(clip.x) > clip.w || std::abs(clip.y) > clip.w || std::abs(clip.z) > clip.w)
                continue; // not rasterised by this camera
            const int cell = cluster_index(clip, dot(depth_row, vec4(p, 1.0f)), dims, slicing);
            ++checked;
            if (!(mask[size_t(cell) * h.dims[3] + i / 32] & (1u << (i % 32)))) {
                ADD_FAILURE() << "light " << i << " missing from cell " << cell << " that holds a point it reaches";
                return 1.0;
            }
        }
    EXPECT_GT(checked, 10000u);
    size_t set = 0;
    for (uint32_t w : mask) set += size_t(__builtin_popcount(w));
    return double(set) / double(size_t(h.dims[0]) * h.dims[1] * h.dims[2] * lights.size());
}
} // namespace

TEST(LightingMathTest, ClusterAssignmentListsEveryLightWhereItShines) {
    const mat4 view = lookAt(vec3(0.0f, 22.0f, 58.0f), vec3(0.0f, 2.0f, 0.0f), vec3(0.0f, 1.0f, 0.0f));
    const double island =
        check_clusters(view, perspective(radians(55.0f), 16.0f / 9.0f, 0.5f, 500.0f), 0.5f, 500.0f, 1);
    const double inside =
        check_clusters(lookAt(vec3(0.0f, 2.0f, 0.0f), vec3(10.0f, 0.0f, 3.0f), vec3(0.0f, 1.0f, 0.0f)),
                       perspective(radians(70.0f), 1.0f, 0.1f, 200.0f), 0.1f, 200.0f, 2);
    const double flat = check_clusters(view, ortho(-40.0f, 40.0f, -25.0f, 25.0f, 1.0f, 150.0f), 1.0f, 150.0f, 3);
    std::printf("bits set: perspective %.4f, camera among the lights %.4f, orthographic %.4f\n", island, inside, flat);
    for (double f : {island, inside, flat}) EXPECT_LT(f, 0.05); // each light reaches a small part of the view
}

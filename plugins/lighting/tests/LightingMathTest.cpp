// The shared lighting GLSL compiled as C++: the seed's formulas on the inputs that break them.
#include "atoll/lighting.hpp"
#include "shadow_fit.hpp"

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
    EXPECT_FLOAT_EQ(light_attenuation(0.0f, vec3(0.5f, 0.125f, 0.0f)), 2.0f); // the seed's default at d = 0
    EXPECT_EQ(light_attenuation(3.0f, vec3(0.0f)), 1.0f);                    // all zero: no falloff, not 1/0
    EXPECT_EQ(light_attenuation(0.0f, vec3(0.0f, 1.0f, 1.0f)), ATOLL_MAX_ATTENUATION); // light on the surface
    for (float d : {0.0f, 1e-30f, 1.0f, 1e20f, k_inf, k_nan, -5.0f})
        for (vec3 c : {vec3(0.0f), vec3(0.5f, 0.125f, 0.0f), vec3(0.0f, 0.0f, 1e6f), vec3(k_nan), vec3(-1.0f)}) {
            const float a = light_attenuation(d, c);
            EXPECT_TRUE(a >= 0.0f && a <= ATOLL_MAX_ATTENUATION) << d << " " << c.x << " -> " << a;
        }
}

TEST(LightingMathTest, SpotConeEdgesAreDefined) {
    const vec3 down(0.0f, -1.0f, 0.0f);
    EXPECT_EQ(spot_factor(down, down, 1.0f, 1.0f), 1.0f);                  // 0 degrees: only the axis
    EXPECT_EQ(spot_factor(vec3(0.1f, -1.0f, 0.0f), down, 1.0f, 1.0f), 0.0f);
    EXPECT_EQ(spot_factor(vec3(0.0f, 1.0f, 0.0f), down, -1.0f, -1.0f), 1.0f); // 180: everything
    EXPECT_EQ(spot_factor(vec3(1.0f, 0.0f, 0.0f), down, -1.0f, -1.0f), 1.0f);
    EXPECT_FLOAT_EQ(spot_factor(down, down, 0.9f, 0.8f), 1.0f);
    EXPECT_EQ(spot_factor(vec3(1.0f, 0.0f, 0.0f), down, 0.9f, 0.8f), 0.0f);
    const float mid = spot_factor(normalize(vec3(std::sin(0.6f), -std::cos(0.6f), 0.0f)), down, std::cos(0.5f), std::cos(0.7f));
    EXPECT_GT(mid, 0.0f);
    EXPECT_LT(mid, 1.0f);
    EXPECT_EQ(spot_factor(vec3(0.0f), vec3(0.0f), 0.9f, 0.8f), 1.0f); // zero vectors fall back to the axis
    EXPECT_EQ(spot_factor(down, down, 0.5f, 0.9f), 1.0f);              // inner wider than outer: hard edge
}

TEST(LightingMathTest, BlinnPhongExtremes) {
    const vec3 n(0.0f, 1.0f, 0.0f), l = normalize(vec3(1.0f, 1.0f, 0.0f));
    const vec2 flat = blinn_phong(n, l, vec3(0.0f, 1.0f, 0.0f), 0.0f);
    EXPECT_FLOAT_EQ(flat.y, 1.0f); // power 0: a flat lobe, never pow(0, 0)
    EXPECT_FLOAT_EQ(flat.x, l.y);
    const vec2 needle = blinn_phong(n, l, vec3(0.0f, 1.0f, 0.0f), 1e4f);
    EXPECT_EQ(needle.y, 0.0f); // off-peak underflows cleanly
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
        light(ATOLL_LIGHT_DIRECTIONAL, vec3(0.0f), vec3(0.0f)),       // zero direction
        light(ATOLL_LIGHT_DIRECTIONAL, vec3(0.0f), vec3(0.0f, 1.0f, -1.0f)), // light == view direction
        light(ATOLL_LIGHT_POINT, p, vec3(0.0f)),                       // light on the surface
        light(ATOLL_LIGHT_SPOT, vec3(0.0f, 2.0f, 0.0f), vec3(0.0f)),   // zero spot axis
        light(ATOLL_LIGHT_SPOT, p, vec3(0.0f, -1.0f, 0.0f)),           // spot on the surface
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

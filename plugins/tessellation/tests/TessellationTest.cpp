// The SDK's tessellation GLSL (atoll/tessellation.glsl) compiled as C++: the factors on the
// stability cases of the issue (near == far, near > far, d = 0, a camera at 1e6, factors over
// the GL's maximum, NaN and negative levels, zero-length edges) and the crack-free property
// (an edge's factor is the same bits whichever patch, in whichever order, computes it).
#include "atoll/tessellation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace atl::glsl;
namespace tess = atl::tessellation;

namespace {
tess::PolicyData policy(uint32_t metric, float near_d = 10.0f, float far_d = 80.0f, float lo = 1.0f, float hi = 64.0f) {
    tess::PolicyData p{};
    p.header = glm::uvec4(tess::k_layout_version, metric, tess::k_fractional_odd, 0u);
    p.levels = glm::vec4(lo, hi, 64.0f, 0.0f);
    p.distance = glm::vec4(near_d, far_d, 0.0f, 0.0f);
    p.screen = glm::vec4(8.0f, 0.5f * 720.0f / std::tan(0.5f * glm::radians(55.0f)), 1280.0f, 720.0f);
    p.eye = glm::vec4(0.0f, 5.0f, 20.0f, 0.0f);
    return p;
}
const float k_nan = std::numeric_limits<float>::quiet_NaN();
const float k_inf = std::numeric_limits<float>::infinity();
} // namespace

TEST(TessellationTest, LimitNeverAnswersBelowOneOrAboveTheMaximum) {
    EXPECT_EQ(atoll_tess_limit(k_nan, 1.0f, 64.0f), 1.0f) << "NaN must not drop the patch";
    EXPECT_EQ(atoll_tess_limit(-5.0f, 1.0f, 64.0f), 1.0f);
    EXPECT_EQ(atoll_tess_limit(0.0f, 1.0f, 64.0f), 1.0f);
    EXPECT_EQ(atoll_tess_limit(-k_inf, 1.0f, 64.0f), 1.0f);
    EXPECT_EQ(atoll_tess_limit(k_inf, 1.0f, 64.0f), 64.0f);
    EXPECT_EQ(atoll_tess_limit(1e30f, 1.0f, 64.0f), 64.0f) << "over GL_MAX_TESS_GEN_LEVEL";
    EXPECT_EQ(atoll_tess_limit(7.5f, 1.0f, 64.0f), 7.5f);
    EXPECT_EQ(atoll_tess_limit(7.5f, 0.0f, 64.0f), 7.5f);
    EXPECT_EQ(atoll_tess_limit(0.5f, -3.0f, 64.0f), 1.0f) << "a minimum below 1 is raised to 1";
    EXPECT_EQ(atoll_tess_limit(5.0f, 8.0f, 4.0f), 8.0f) << "min above max: min wins, still >= 1";
    EXPECT_EQ(atoll_tess_limit(5.0f, k_nan, k_nan), 1.0f);
}

TEST(TessellationTest, DistanceRampIsTheSeedsWithAGuardedDenominator) {
    EXPECT_FLOAT_EQ(atoll_tess_distance_ramp(45.0f, 10.0f, 80.0f), 0.5f);
    EXPECT_EQ(atoll_tess_distance_ramp(0.0f, 10.0f, 80.0f), 1.0f) << "d = 0";
    EXPECT_EQ(atoll_tess_distance_ramp(1e6f, 10.0f, 80.0f), 0.0f) << "a camera at 1e6";
    EXPECT_EQ(atoll_tess_distance_ramp(k_nan, 10.0f, 80.0f), 0.0f);
    // near == far: a step at near, not 0/0.
    EXPECT_EQ(atoll_tess_distance_ramp(5.0f, 10.0f, 10.0f), 1.0f);
    EXPECT_EQ(atoll_tess_distance_ramp(10.0f, 10.0f, 10.0f), 1.0f);
    EXPECT_EQ(atoll_tess_distance_ramp(10.5f, 10.0f, 10.0f), 0.0f);
    // near > far: the same step, never a negative ramp.
    EXPECT_EQ(atoll_tess_distance_ramp(5.0f, 80.0f, 10.0f), 1.0f);
    EXPECT_EQ(atoll_tess_distance_ramp(50.0f, 80.0f, 10.0f), 1.0f);
    EXPECT_EQ(atoll_tess_distance_ramp(90.0f, 80.0f, 10.0f), 0.0f);
    // A span of one ulp still gives a value in [0, 1].
    const float s = atoll_tess_distance_ramp(10.0f, 10.0f, std::nextafter(10.0f, 20.0f));
    EXPECT_TRUE(s >= 0.0f && s <= 1.0f);
}

TEST(TessellationTest, EveryMetricGivesAFactorInRangeOnExtremeInputs) {
    const vec3 points[] = {vec3(0.0f, 5.0f, 20.0f) /* the eye */,
                           vec3(1e6f, 0.0f, 0.0f),
                           vec3(-1e6f, 1e6f, 0.0f),
                           vec3(0.0f),
                           vec3(1e-30f, 0.0f, 0.0f),
                           vec3(3.0f, 1.0f, -2.0f)};
    for (uint32_t metric : {tess::k_uniform, tess::k_distance, tess::k_screen, tess::k_deviation})
        for (float near_d : {0.0f, 10.0f, 80.0f})
            for (float far_d : {0.0f, 10.0f, 80.0f})
                for (float target : {1e-3f, 8.0f, 1e6f})
                    for (const vec3 &a : points)
                        for (const vec3 &b : points) {
                            auto p = policy(metric, near_d, far_d);
                            p.screen.x = target;
                            const float e = atoll_tess_surface_edge_level(p, a, b, target > 1.0f ? 1e35f : 0.3f);
                            const float i = atoll_tess_inside_level(p, (a + b) * 0.5f, e, e);
                            ASSERT_TRUE(e >= 1.0f && e <= 64.0f) << metric << " " << e;
                            ASSERT_TRUE(i >= 1.0f && i <= 64.0f) << metric << " " << i;
                        }
}

TEST(TessellationTest, ScreenMetricOnDegenerateEdges) {
    const auto p = policy(tess::k_screen);
    const vec3 eye(p.eye);
    EXPECT_EQ(atoll_tess_edge_level(p, vec3(1.0f), vec3(1.0f)), 1.0f) << "a zero-length edge (zero-area patch)";
    EXPECT_EQ(atoll_tess_edge_level(p, eye - vec3(1, 0, 0), eye + vec3(1, 0, 0)), 64.0f) << "the camera on the edge";
    EXPECT_EQ(atoll_tess_edge_level(p, eye, eye), 1.0f) << "a zero-length edge at the camera";
    // The level goes as 1 / distance to the edge's midpoint.
    const float far_level = atoll_tess_screen_level(p, vec3(0, 0, -20), vec3(1, 0, -20));
    const float near_level = atoll_tess_screen_level(p, vec3(0, 2.5f, 0), vec3(1, 2.5f, 0));
    EXPECT_NEAR(near_level / far_level, std::sqrt(0.25 + 25.0 + 1600.0) / std::sqrt(0.25 + 6.25 + 400.0), 1e-4);
}

// Crack-free: both patches that share an edge compute its factor from its two endpoints, each
// in its own corner order; the answers must be the same bits.
TEST(TessellationTest, EdgeFactorIsSymmetricBitForBit) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-200.0f, 200.0f);
    for (uint32_t metric : {tess::k_distance, tess::k_screen, tess::k_deviation}) {
        const auto p = policy(metric);
        for (int k = 0; k < 20000; ++k) {
            const vec3 a(u(rng), u(rng) * 0.1f, u(rng)), b(u(rng), u(rng) * 0.1f, u(rng));
            ASSERT_EQ(atoll_tess_surface_edge_level(p, a, b, 0.05f), atoll_tess_surface_edge_level(p, b, a, 0.05f));
        }
    }
}

TEST(TessellationTest, FrustumTestCullsOnlyBoxesFullyOutside) {
    const mat4 vp = mat4(1.0f); // clip space = world space: the cube [-1, 1]^3
    EXPECT_FALSE(atoll_tess_outside_frustum(vp, vec3(-0.5f), vec3(0.5f)));
    EXPECT_FALSE(atoll_tess_outside_frustum(vp, vec3(-5.0f), vec3(5.0f))) << "a box around the view";
    EXPECT_FALSE(atoll_tess_outside_frustum(vp, vec3(0.9f, 0, 0), vec3(3.0f, 0, 0))) << "straddling a plane";
    EXPECT_TRUE(atoll_tess_outside_frustum(vp, vec3(1.5f, 0, 0), vec3(3.0f, 0, 0)));
    EXPECT_TRUE(atoll_tess_outside_frustum(vp, vec3(0, 0, -9.0f), vec3(0, 0, -2.0f)));
    EXPECT_FALSE(atoll_tess_outside_frustum(vp, vec3(0.0f), vec3(0.0f))) << "a zero-area box inside";
}

TEST(TessellationTest, DeviationMetricFollowsTheCurvature) {
    auto p = policy(tess::k_deviation);
    p.screen.x = 0.5f; // half a pixel of chord error
    const vec3 a(0.0f, 0.0f, -10.0f), b(4.0f, 0.0f, -10.0f);
    EXPECT_EQ(atoll_tess_surface_edge_level(p, a, b, 0.0f), 1.0f) << "a flat surface needs no subdivision";
    EXPECT_EQ(atoll_tess_surface_edge_level(p, a, b, -1.0f),
              atoll_tess_screen_level(p, a, b) > 64.0f
                  ? 64.0f
                  : atoll_tess_limit(atoll_tess_screen_level(p, a, b), 1.0f, 64.0f))
        << "unknown curvature: the screen metric";
    EXPECT_EQ(atoll_tess_surface_edge_level(p, a, b, k_nan), atoll_tess_surface_edge_level(p, a, b, -1.0f));
    // Four times the curvature, twice the segments; the chord error n segments leave is the target.
    const float n1 = atoll_tess_deviation_level(p, a, b, 0.01f), n4 = atoll_tess_deviation_level(p, a, b, 0.04f);
    EXPECT_NEAR(n4 / n1, 2.0f, 1e-4f);
    const float d = length(0.5f * (a + b) - vec3(p.eye)), segment = 4.0f / n1;
    EXPECT_NEAR(0.01f * segment * segment / 8.0f * p.screen.y / d, 0.5f, 1e-3f);
    EXPECT_EQ(atoll_tess_surface_edge_level(p, a, b, k_inf), 64.0f);
}

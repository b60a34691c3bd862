// Runs the shared GLSL math (shaders/atoll/common.glsl) on the CPU through GLM.
#include "atoll/glsl.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace g = atl::glsl;

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

void expect_near(const glm::vec3 &actual, const glm::vec3 &expected, float tolerance = 1e-6f) {
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(actual[i], expected[i], tolerance) << "component " << i;
}

bool finite(const glm::vec3 &v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

} // namespace

TEST(SharedMathTest, Saturate) {
    EXPECT_EQ(g::saturate(0.25f), 0.25f);
    EXPECT_EQ(g::saturate(-1.0f), 0.0f);
    EXPECT_EQ(g::saturate(2.0f), 1.0f);
    EXPECT_EQ(g::saturate(-kInf), 0.0f);
    EXPECT_EQ(g::saturate(kInf), 1.0f);
    // NaN is not tested: GLM's clamp returns NaN for it, GPUs commonly return 0.
}

TEST(SharedMathTest, SafeNormalize) {
    const glm::vec3 fallback(0.0f, 1.0f, 0.0f);
    expect_near(g::safe_normalize(glm::vec3(3.0f, 0.0f, 4.0f), fallback), {0.6f, 0.0f, 0.8f});
    EXPECT_EQ(g::safe_normalize(glm::vec3(0.0f), fallback), fallback);
    EXPECT_EQ(g::safe_normalize(glm::vec3(1e-21f, 0.0f, 0.0f), fallback), fallback);
    EXPECT_EQ(g::safe_normalize(glm::vec3(kNaN, 1.0f, 0.0f), fallback), fallback);
    EXPECT_EQ(g::safe_normalize(glm::vec3(1.0f, kNaN, 0.0f), fallback), fallback);
    EXPECT_EQ(g::safe_normalize(glm::vec3(kInf, 0.0f, 0.0f), fallback), fallback);
    // Lengths just above the threshold, and ones whose square would overflow, still normalize.
    expect_near(g::safe_normalize(glm::vec3(0.0f, 0.0f, -1e-19f), fallback), {0.0f, 0.0f, -1.0f});
    expect_near(g::safe_normalize(glm::vec3(1e30f, 1e30f, 0.0f), fallback), {0.70710678f, 0.70710678f, 0.0f});
}

TEST(SharedMathTest, SafeDiv) {
    EXPECT_EQ(g::safe_div(1.0f, 0.0f, 7.0f), 7.0f);
    EXPECT_EQ(g::safe_div(0.0f, 0.0f, 7.0f), 7.0f);
    EXPECT_EQ(g::safe_div(6.0f, 3.0f, 7.0f), 2.0f);
    EXPECT_EQ(g::safe_div(-6.0f, 3.0f, 7.0f), -2.0f);
    EXPECT_EQ(g::safe_div(1e30f, 1e-30f, 7.0f), 7.0f); // overflows to infinity
    EXPECT_EQ(g::safe_div(kNaN, 1.0f, 7.0f), 7.0f);
    EXPECT_EQ(g::safe_div(1.0f, kInf, 7.0f), 0.0f);
}

TEST(SharedMathTest, LinearToSrgb) {
    EXPECT_EQ(g::linear_to_srgb(0.0f), 0.0f);
    EXPECT_NEAR(g::linear_to_srgb(1.0f), 1.0f, 1e-6f);
    EXPECT_NEAR(g::linear_to_srgb(0.0031308f), 0.0404499f, 1e-6f); // 12.92 * 0.0031308
    EXPECT_NEAR(g::linear_to_srgb(0.5f), 0.735357f, 1e-5f);        // 1.055 * 0.5^(1/2.4) - 0.055
    expect_near(g::linear_to_srgb(glm::vec3(0.0f, 0.5f, 1.0f)), {0.0f, 0.735357f, 1.0f}, 1e-5f);
}

TEST(SharedMathTest, SkyGradient) {
    const glm::vec3 horizon(0.8f, 0.7f, 0.6f), zenith(0.1f, 0.3f, 0.9f), ground(0.2f, 0.15f, 0.1f);
    const auto sky = [&](glm::vec3 dir, float sharpness = 2.0f) {
        return g::sky_gradient(dir, horizon, zenith, ground, sharpness);
    };
    expect_near(sky({0.0f, 1.0f, 0.0f}), zenith);
    expect_near(sky({0.0f, 5.0f, 0.0f}), zenith); // direction need not be normalized
    expect_near(sky({1.0f, 0.0f, 0.0f}), horizon);
    expect_near(sky({0.0f, -1.0f, 0.0f}), ground);
    expect_near(sky({1.0f, -0.1f, 0.0f}), glm::mix(horizon, ground, 4.0f * 0.0995037f), 1e-5f);

    const glm::vec3 zero = sky(glm::vec3(0.0f));
    EXPECT_TRUE(finite(zero));
    expect_near(zero, horizon);
    EXPECT_TRUE(finite(sky(glm::vec3(kNaN)))); // falls back to horizontal as well
    EXPECT_TRUE(finite(sky({0.0f, 0.5f, 0.5f}, 0.0f)));
}

// The tone curves compiled as C++ from the GLSL the GPU runs, on the inputs that break curves:
// zero, the largest half float, and what exposure can make of it.
#include "atoll/glsl.hpp"

#define ATOLL_FN inline
namespace atl::glsl {
#include "tonemap.glsl"
}
#undef ATOLL_FN

#include <gtest/gtest.h>

#include <cmath>

using namespace atl::glsl;

namespace {
bool finite(vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
const int k_curves[] = {TONEMAP_NONE, TONEMAP_REINHARD, TONEMAP_ACES};
} // namespace

TEST(TonemapMathTest, ZeroStaysBlackAndHalfMaxIsWhite) {
    for (int curve : k_curves) {
        for (float ev : {-16.0f, 0.0f, 16.0f}) {
            EXPECT_EQ(tonemap_display(vec3(0.0f), ev, curve), vec3(0.0f)) << curve << " " << ev;
            const vec3 top = tonemap_display(vec3(65504.0f), ev, curve);
            ASSERT_TRUE(finite(top)) << curve << " " << ev;
            if (ev >= 0.0f) EXPECT_GT(top.x, 0.999f) << curve << " " << ev;
        }
    }
    EXPECT_TRUE(finite(tonemap_aces_fit(vec3(65504.0f * 65536.0f)))) << "the squares of 2^16 * half max fit a float";
}

TEST(TonemapMathTest, CurvesAreMonotonicAndBelowOne) {
    for (int curve : k_curves) {
        float previous = -1.0f;
        for (float x = 0.0f; x < 100.0f; x += 0.01f) {
            const float y = tonemap_display(vec3(x), 0.0f, curve).x;
            ASSERT_GE(y, previous) << "curve " << curve << " at " << x;
            ASSERT_LE(y, 1.0f);
            previous = y;
        }
    }
}

TEST(TonemapMathTest, KnownValues) {
    EXPECT_FLOAT_EQ(tonemap_reinhard(vec3(1.0f)).x, 0.5f);
    EXPECT_FLOAT_EQ(tonemap_expose(vec3(1.0f), 2.0f).x, 4.0f);
    // Narkowicz's fit: (x(2.51x + 0.03)) / (x(2.43x + 0.59) + 0.14) at x = 1.
    EXPECT_NEAR(tonemap_aces_fit(vec3(1.0f)).x, 2.54f / 3.16f, 1e-6f);
    // none: the sRGB transfer alone, clipped at 1.
    EXPECT_NEAR(tonemap_display(vec3(0.5f), 0.0f, TONEMAP_NONE).x, 0.735357f, 1e-5f);
    EXPECT_NEAR(tonemap_display(vec3(2.0f), 0.0f, TONEMAP_NONE).x, 1.0f, 1e-6f); // clipped: 1.055 - 0.055
}

// The haze's GLSL (shaders/haze.glsl) compiled as C++: the optical depth against its closed form
// and its limits, and the amount in [0, 1] for extreme eyes, directions and distances. The GL
// tier (SkySunHazeGLTest) checks that llvmpipe blends by the same function.
#include "atoll/glsl.hpp"

#define ATOLL_FN inline
namespace atl::glsl {
#include "shaders/haze.glsl"
} // namespace atl::glsl
#undef ATOLL_FN

#include <gtest/gtest.h>

#include <cmath>

TEST(SkyHazeMathTest, OpticalDepthAndAmount) {
    using atl::glsl::haze_amount;
    using atl::glsl::haze_optical_depth;
    EXPECT_FLOAT_EQ(haze_optical_depth(0.5f, 0.0f, 3.0f, -0.5f, 4.0f), 2.0f);
    // Uniform haze is the limit of a vanishing falloff, and a horizontal ray the limit of dir_y -> 0.
    EXPECT_NEAR(haze_optical_depth(0.5f, 1e-7f, 3.0f, -0.5f, 4.0f), 2.0f, 1e-5f);
    EXPECT_NEAR(haze_optical_depth(0.5f, 0.3f, 0.0f, 0.0f, 4.0f), 2.0f, 1e-5f);
    // Closed form: density e^(-k y0) (1 - e^(-k dy D)) / (k dy).
    const float k = 0.3f, y0 = 2.0f, dy = 0.6f, D = 10.0f;
    EXPECT_NEAR(haze_optical_depth(0.1f, k, y0, dy, D),
                0.1f * std::exp(-k * y0) * (1 - std::exp(-k * dy * D)) / (k * dy), 1e-6f);
    EXPECT_EQ(haze_amount(1.0f, 0.0f, 0.0f, 0.0f, 0.0f), 0.0f);
    for (float eye : {-1e30f, -1e6f, 0.0f, 1e6f, 1e30f})
        for (float dy : {-1.0f, -1e-9f, 0.0f, 1e-9f, 1.0f})
            for (float dist : {0.0f, 1e-6f, 1.0f, 1e7f, 1e30f})
                for (float falloff : {0.0f, 1e-6f, 10.0f}) {
                    const float a = haze_amount(10.0f, falloff, eye, dy, dist);
                    EXPECT_TRUE(a >= 0.0f && a <= 1.0f)
                        << eye << " " << dy << " " << dist << " " << falloff << ": " << a;
                }
}

// Depth of field's GLSL compiled as C++: the Gaussian's weights and radius, linear depth and
// the thin-lens circle of confusion on the inputs that break them.
#include "atoll/glsl.hpp"

#define ATOLL_FN inline
namespace atl::glsl {
#include "dof.glsl"
}
#undef ATOLL_FN

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace atl::glsl;

TEST(DofMathTest, GaussianWeightsSumToOneOverAboutThreeSigma) {
    for (float sigma : {0.5f, 1.0f, 2.5f, 6.0f, 21.0f}) {
        const int r = dof_radius(sigma);
        EXPECT_EQ(r, int(std::ceil(3.0f * sigma))) << sigma;
        double sum = 0, second = 0;
        for (int k = -r; k <= r; ++k) sum += dof_weight(float(k), sigma);
        for (int k = -r; k <= r; ++k) second += dof_weight(float(k), sigma) / sum * k * k;
        // Normalised, the discrete kernel keeps the continuous Gaussian's sigma within 2% from
        // sigma 1 up (the 3-sigma cut takes about 1.5%; below 1 the sampling dominates).
        if (sigma >= 1.0f) {
            EXPECT_NEAR(std::sqrt(second), sigma, 0.02 * sigma) << sigma;
        }
        // What 3 sigma leaves out: the tail weight is under 1.2% of the centre's.
        EXPECT_LT(dof_weight(float(r), sigma) / dof_weight(0.0f, sigma), 0.012f) << sigma;
    }
}

TEST(DofMathTest, SigmaZeroIsADeltaAndNeverZeroOverZero) {
    for (float sigma : {0.0f, 1e-30f, 1e-3f, -1.0f, std::numeric_limits<float>::quiet_NaN()}) {
        EXPECT_EQ(dof_radius(sigma), 0) << sigma;
        EXPECT_EQ(dof_weight(0.0f, sigma), 1.0f) << sigma;
        EXPECT_EQ(dof_weight(1.0f, sigma), 0.0f) << sigma;
    }
    EXPECT_EQ(dof_radius(1000.0f), 3000);
    EXPECT_GT(dof_weight(2999.0f, 1000.0f), 0.0f);
    EXPECT_TRUE(std::isfinite(dof_weight(1e6f, 1000.0f)));
}

TEST(DofMathTest, LinearDepthStaysBetweenNearAndFar) {
    EXPECT_NEAR(dof_linear_depth(0.0f, 0.1f, 1000.0f), 0.1f, 1e-6f);
    EXPECT_NEAR(dof_linear_depth(1.0f, 0.1f, 1000.0f), 1000.0f, 1e-2f);
    for (float n : {1e-4f, 0.1f, 1.0f}) {
        const float f = n * 1e7f; // near/far ratio 1e7
        for (float d = 0.0f; d <= 1.0f; d += 1.0f / 4096.0f) {
            const float z = dof_linear_depth(d, n, f);
            ASSERT_TRUE(std::isfinite(z)) << d;
            ASSERT_GE(z, n * 0.999f) << d;
            ASSERT_LE(z, f) << d;
        }
        EXPECT_EQ(dof_linear_depth(1.0f, n, f), f) << "the sky is at the far plane";
    }
}

TEST(DofMathTest, CircleOfConfusion) {
    const float t = std::tan(0.5f * 50.0f * 3.14159265f / 180.0f);
    // In focus: no blur. Zero aperture: no blur anywhere, the sky included.
    EXPECT_EQ(dof_coc_pixels(10.0f, 10.0f, 0.4f, 0.05f, t, 360.0f, 48.0f), 0.0f);
    EXPECT_EQ(dof_coc_pixels(500.0f, 10.0f, 0.0f, 0.05f, t, 360.0f, 48.0f), 0.0f);
    // A f |z - z_f| / (z (z_f - f)) * height / (2 tan(fov / 2)), by hand at z = 5.
    EXPECT_NEAR(dof_coc_pixels(5.0f, 10.0f, 0.4f, 0.05f, t, 360.0f, 1e9f),
                0.4f * 5.0f / (5.0f * 9.95f) * 360.0f / (2.0f * t), 1e-3f);
    // Focus distance equal to (or inside) the focal length: the image plane is at infinity.
    EXPECT_EQ(dof_coc_pixels(5.0f, 0.05f, 0.4f, 0.05f, t, 360.0f, 48.0f), 48.0f);
    EXPECT_EQ(dof_coc_pixels(5.0f, 0.01f, 0.4f, 0.05f, t, 360.0f, 48.0f), 48.0f);
    // Nearly equal: huge, capped, finite.
    EXPECT_EQ(dof_coc_pixels(5.0f, 0.0500001f, 0.4f, 0.05f, t, 360.0f, 48.0f), 48.0f);
    // Sky focus (focus at far): finite everywhere.
    for (float z : {0.1f, 1.0f, 100.0f, 500.0f})
        EXPECT_TRUE(std::isfinite(dof_coc_pixels(z, 500.0f, 0.4f, 0.05f, t, 360.0f, 48.0f)));
    EXPECT_NEAR(dof_sigma_of_coc(8.0f), 2.0f, 0.0f);
}

TEST(DofMathTest, SeedBlendAndBleedingMask) {
    EXPECT_EQ(dof_seed_blend(0.5f, 0.5f, 300.0f), 0.0f);
    EXPECT_EQ(dof_seed_blend(1.0f, 0.9f, 300.0f), 1.0f);
    EXPECT_NEAR(dof_seed_blend(0.99f, 0.989f, 300.0f), 0.3f, 1e-3f);
    // Behind the centre: always. In front and sharp: never. In front and blurred enough to
    // reach the centre: yes.
    EXPECT_EQ(dof_tap_mask(10.0f, 20.0f, 0.0f, 5.0f), 1.0f);
    EXPECT_EQ(dof_tap_mask(10.0f, 5.0f, 0.0f, 5.0f), 0.0f);
    EXPECT_EQ(dof_tap_mask(10.0f, 5.0f, 4.0f, 5.0f), 1.0f);
}

// A step in the depth under the focus point (1 m to 100 m): the focus approaches it
// exponentially, never jumping, at the same pace whatever the frame rate; time constant 0 jumps.
TEST(DofMathTest, AutofocusApproachesADepthStepExponentially) {
    const float tau = 0.25f, near = 1.0f, far = 100.0f;
    for (float fps : {15.0f, 30.0f, 60.0f, 144.0f}) {
        const float dt = 1.0f / fps;
        float focus = near, previous = near;
        for (int frame = 1; float(frame) * dt <= 1.0f; ++frame) {
            focus = dof_focus_ease(focus, far, dt, tau);
            const float t = float(frame) * dt;
            EXPECT_NEAR(far - focus, (far - near) * std::exp(-t / tau), 1e-3f * (far - near)) << fps << " fps, " << t;
            EXPECT_GT(focus, previous) << "towards the target, every frame";
            EXPECT_LT(focus - previous, (far - near) * dt / tau) << "no frame jumps further than the slope at the step";
            previous = focus;
        }
    }
    EXPECT_EQ(dof_focus_ease(near, far, 0.0f, tau), near) << "no time, no change";
    EXPECT_EQ(dof_focus_ease(near, far, 0.1f, 0.0f), far) << "time constant 0: the target at once";
    EXPECT_EQ(dof_focus_ease(near, far, -0.1f, tau), far) << "time stepped back: start over";
    EXPECT_EQ(dof_focus_ease(near, far, 0.1f, std::numeric_limits<float>::quiet_NaN()), far);
}

// Image metrics and the Pareto set, against values worked out by hand and an independent,
// direct (non-separable) SSIM written here from the paper's definitions.
#include "metrics/image_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using atl::image::Image;
namespace m = atl::metrics;

namespace {

Image filled(uint32_t w, uint32_t h, float r, float g, float b, float a = 1.0f) {
    Image im{w, h, {}};
    for (size_t k = 0; k < static_cast<size_t>(w) * h; ++k) im.pixels.insert(im.pixels.end(), {r, g, b, a});
    return im;
}

// Deterministic, structured content: a ramp plus a hash, different per channel.
Image pattern(uint32_t w, uint32_t h, uint32_t seed) {
    Image im = filled(w, h, 0, 0, 0);
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x)
            for (uint32_t c = 0; c < 3; ++c) {
                const uint32_t hash = (x * 73856093u) ^ (y * 19349663u) ^ ((c + 1) * 83492791u) ^ (seed * 2654435761u);
                im.at(x, y)[c] = 0.5f * static_cast<float>(x + y) / static_cast<float>(w + h) +
                                 0.5f * static_cast<float>(hash % 1000u) / 1000.0f;
            }
    return im;
}

// SSIM straight from Wang et al. 2004, eq. 13 with the 11x11 Gaussian window (sigma 1.5)
// weighting each local statistic, evaluated window by window without separability.
double direct_ssim(const Image &a, const Image &b, double range) {
    double w[11][11], sum = 0;
    for (int i = 0; i < 11; ++i)
        for (int j = 0; j < 11; ++j)
            sum += w[i][j] = std::exp(-((i - 5) * (i - 5) + (j - 5) * (j - 5)) / (2 * 1.5 * 1.5));
    const double c1 = std::pow(0.01 * range, 2), c2 = std::pow(0.03 * range, 2);
    double total = 0;
    for (int c = 0; c < 3; ++c) {
        double channel = 0;
        int windows = 0;
        for (uint32_t y0 = 0; y0 + 11 <= a.height; ++y0)
            for (uint32_t x0 = 0; x0 + 11 <= a.width; ++x0, ++windows) {
                double mx = 0, my = 0;
                for (int i = 0; i < 11; ++i)
                    for (int j = 0; j < 11; ++j) {
                        mx += w[i][j] / sum * a.at(x0 + j, y0 + i)[c];
                        my += w[i][j] / sum * b.at(x0 + j, y0 + i)[c];
                    }
                double vx = 0, vy = 0, cov = 0;
                for (int i = 0; i < 11; ++i)
                    for (int j = 0; j < 11; ++j) {
                        const double dx = a.at(x0 + j, y0 + i)[c] - mx, dy = b.at(x0 + j, y0 + i)[c] - my;
                        vx += w[i][j] / sum * dx * dx;
                        vy += w[i][j] / sum * dy * dy;
                        cov += w[i][j] / sum * dx * dy;
                    }
                channel += (2 * mx * my + c1) * (2 * cov + c2) / ((mx * mx + my * my + c1) * (vx + vy + c2));
            }
        total += channel / windows;
    }
    return total / 3;
}

} // namespace

TEST(ImageMetricsTest, IdenticalImages) {
    const Image a = pattern(23, 17, 1);
    EXPECT_EQ(m::rmse(a, a), 0.0);
    EXPECT_EQ(m::psnr(0.0, 1.0), std::numeric_limits<double>::infinity());
    EXPECT_NEAR(m::ssim(a, a, 1.0), 1.0, 1e-12);
    const auto c = m::compare(a, a, 1.0);
    EXPECT_EQ(c.rmse, 0.0);
    EXPECT_TRUE(std::isinf(c.psnr));
}

TEST(ImageMetricsTest, ConstantOffsetGivesOffsetAsRmse) {
    Image a = pattern(16, 16, 2), b = a;
    for (size_t k = 0; k < b.pixels.size(); ++k) b.pixels[k] += k % 4 == 3 ? 5.0f : 0.125f; // alpha is ignored
    EXPECT_NEAR(m::rmse(a, b), 0.125, 1e-7);
    EXPECT_NEAR(m::psnr(0.125, 1.0), 20 * std::log10(8.0), 1e-12); // 18.0618 dB
    EXPECT_NEAR(m::psnr(0.1, 1.0), 20.0, 1e-12);
    EXPECT_NEAR(m::psnr(0.1, 2.0), 20.0 + 20 * std::log10(2.0), 1e-12);
}

TEST(ImageMetricsTest, RmseOfTwoPixelsByHand) {
    Image a = filled(2, 1, 0, 0, 0), b = filled(2, 1, 0, 0, 0);
    b.at(0, 0)[0] = 0.1f, b.at(0, 0)[1] = 0.2f, b.at(0, 0)[2] = 0.3f, b.at(1, 0)[2] = 0.6f;
    // (0.01 + 0.04 + 0.09 + 0.36) / 6 values = 0.08333...
    EXPECT_NEAR(m::rmse(a, b), std::sqrt(0.5 / 6.0), 1e-7);
}

TEST(ImageMetricsTest, SsimOfConstantImagesByHand) {
    // Flat images: no variance and no covariance, so SSIM is the luminance term alone,
    // (2ab + C1) / (a^2 + b^2 + C1) with C1 = (0.01 L)^2.
    const Image a = filled(11, 11, 0.5f, 0.5f, 0.5f), b = filled(11, 11, 0.25f, 0.25f, 0.25f);
    EXPECT_NEAR(m::ssim(a, b, 1.0), (0.25 + 1e-4) / (0.3125 + 1e-4), 1e-12); // 0.800064
    EXPECT_NEAR(m::ssim(a, b, 2.0), (0.25 + 4e-4) / (0.3125 + 4e-4), 1e-12);
    // Channels are averaged: only red differs here.
    const Image c = filled(12, 11, 0.5f, 0.25f, 0.25f);
    EXPECT_NEAR(m::ssim(filled(12, 11, 0.25f, 0.25f, 0.25f), c, 1.0), (2 + (0.25 + 1e-4) / (0.3125 + 1e-4)) / 3, 1e-12);
}

TEST(ImageMetricsTest, SsimMatchesDirectComputation) {
    const Image a = pattern(14, 12, 3), b = pattern(14, 12, 4);
    const double fast = m::ssim(a, b, 1.0);
    EXPECT_NEAR(fast, direct_ssim(a, b, 1.0), 1e-12);
    EXPECT_LT(fast, 0.9); // different noise: clearly not the same image
    EXPECT_NEAR(m::ssim(b, a, 1.0), fast, 1e-12);
    // A larger data range makes C1 and C2 larger, which pulls SSIM towards 1.
    EXPECT_GT(m::ssim(a, b, 10.0), fast);
    EXPECT_NEAR(m::ssim(a, b, 10.0), direct_ssim(a, b, 10.0), 1e-12);
}

TEST(ImageMetricsTest, InvertedStructureHasNegativeSsim) {
    const Image a = pattern(16, 16, 5);
    Image b = a;
    for (size_t k = 0; k < b.pixels.size(); ++k)
        if (k % 4 != 3) b.pixels[k] = 1.0f - b.pixels[k];
    EXPECT_LT(m::ssim(a, b, 1.0), 0.0);
}

TEST(ImageMetricsTest, RefusesMismatchedOrTinyImages) {
    const Image a = filled(16, 16, 0, 0, 0), b = filled(16, 15, 0, 0, 0);
    try {
        m::rmse(a, b);
        FAIL() << "no exception";
    } catch (const m::MetricError &e) {
        EXPECT_NE(std::string(e.what()).find("16x16 against 16x15"), std::string::npos) << e.what();
    }
    EXPECT_THROW(m::ssim(a, b, 1.0), m::MetricError);
    EXPECT_THROW(m::ssim(filled(10, 30, 0, 0, 0), filled(10, 30, 0, 0, 0), 1.0), m::MetricError);
    EXPECT_THROW(m::ssim(a, a, 0.0), m::MetricError);
    EXPECT_THROW(m::rmse(Image{}, Image{}), m::MetricError);
}

TEST(ImageMetricsTest, NonFiniteValuesAreCountedAndNeverLookSmall) {
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    Image a = filled(12, 12, 0.5f, 0.5f, 0.5f);
    const Image ref = a;
    a.at(0, 0)[1] = nan;
    a.at(1, 0)[3] = nan; // alpha counts for NaN
    a.at(2, 0)[0] = -inf;
    a.at(3, 0)[0] = nan, a.at(3, 0)[1] = inf; // one pixel, both kinds
    a.at(4, 0)[2] = -7.0f;
    a.at(5, 0)[3] = 100.0f; // alpha is not a colour: not in max_abs
    const auto n = m::count_non_finite(a);
    EXPECT_EQ(n.nan_pixels, 3u);
    EXPECT_EQ(n.inf_pixels, 2u);
    EXPECT_EQ(n.max_abs, 7.0);
    EXPECT_TRUE(std::isnan(m::rmse(a, ref)));
    EXPECT_TRUE(std::isnan(m::psnr(m::rmse(a, ref), 1.0)));
    EXPECT_TRUE(std::isnan(m::compare(a, ref, 1.0).ssim));
    EXPECT_EQ(m::count_non_finite(ref).nan_pixels, 0u);
}

TEST(ImageMetricsTest, ParetoFront) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::vector<std::pair<double, double>> points = {{1, 5},   {2, 3},     {3, 3}, {4, 1}, {2.5, 4},
                                                           {nan, 0}, {0.5, nan}, {4, 1}, {5, 0}};
    const std::vector<bool> expected = {true, true, false, true, false, false, false, true, true};
    EXPECT_EQ(m::pareto_front(points), expected);
    EXPECT_TRUE(m::pareto_front({}).empty());
    EXPECT_EQ(m::pareto_front({{1, 1}}), std::vector<bool>{true});
}

// Reference: up (0, 1, 0) everywhere; column 0 is border (alpha 0.5), column 3 background
// (alpha 0), the rest interior. The test tilts each pixel by a known angle about z.
TEST(ImageMetricsTest, AngularErrorSeparatesInteriorAndBorderByReferenceAlpha) {
    Image ref = filled(4, 2, 0, 1, 0);
    for (uint32_t y = 0; y < 2; ++y) ref.at(0, y)[3] = 0.5f, ref.at(3, y)[3] = 0.0f;
    Image test = ref;
    const double deg[4] = {30, 1, 3, 90}; // per column; column 3 is ignored
    for (uint32_t y = 0; y < 2; ++y)
        for (uint32_t x = 0; x < 4; ++x) {
            const double a = (deg[x] + y) * 3.14159265358979323846 / 180.0; // row 1 adds a degree
            // Scaled by 2: vectors are normalised, so length does not count.
            test.at(x, y)[0] = float(2 * std::sin(a)), test.at(x, y)[1] = float(2 * std::cos(a));
            test.at(x, y)[2] = 0.0f, test.at(x, y)[3] = 1.0f; // the test's alpha is not used
        }
    const auto e = m::angular_error(test, ref);
    EXPECT_EQ(e.interior.pixels, 4u);
    EXPECT_EQ(e.border.pixels, 2u);
    EXPECT_NEAR(e.interior.mean_deg, (1 + 2 + 3 + 4) / 4.0, 1e-4);
    EXPECT_NEAR(e.interior.max_deg, 4.0, 1e-4);
    EXPECT_NEAR(e.border.mean_deg, 30.5, 1e-4);
    EXPECT_NEAR(e.border.max_deg, 31.0, 1e-4);
}

TEST(ImageMetricsTest, AngularErrorIsAccurateForTinyAnglesAndExactForEqualVectors) {
    const Image ref = filled(3, 3, 0.3f, 0.9f, -0.2f);
    EXPECT_EQ(m::angular_error(ref, ref).interior.max_deg, 0.0);
    // 1e-3 degrees: acos(dot) in single precision would round this to 0 or to ~0.02.
    Image up = filled(1, 1, 0, 1, 0), tilted = up;
    const double a = 1e-3 * 3.14159265358979323846 / 180.0;
    tilted.pixels[0] = float(std::sin(a)), tilted.pixels[1] = float(std::cos(a));
    EXPECT_NEAR(m::angular_error(tilted, up).interior.mean_deg, 1e-3, 1e-6);
    // Opposite vectors: 180 degrees.
    Image down = filled(1, 1, 0, -1, 0);
    EXPECT_NEAR(m::angular_error(down, up).interior.max_deg, 180.0, 1e-9);
}

TEST(ImageMetricsTest, AngularErrorReportsBrokenVectorsAsNaNAndRefusesMismatches) {
    Image ref = filled(2, 1, 0, 1, 0);
    ref.at(1, 0)[3] = 0.5f;
    Image test = ref;
    test.at(0, 0)[0] = std::numeric_limits<float>::quiet_NaN();
    test.at(1, 0)[0] = test.at(1, 0)[1] = test.at(1, 0)[2] = 0.0f; // zero vector: no direction
    const auto e = m::angular_error(test, ref);
    EXPECT_TRUE(std::isnan(e.interior.mean_deg) && std::isnan(e.interior.max_deg));
    EXPECT_TRUE(std::isnan(e.border.mean_deg) && std::isnan(e.border.max_deg));
    // Only interior pixels: the border has none and says so with NaN, not 0.
    const auto only = m::angular_error(filled(2, 2, 0, 1, 0), filled(2, 2, 0, 1, 0));
    EXPECT_EQ(only.border.pixels, 0u);
    EXPECT_TRUE(std::isnan(only.border.mean_deg));
    EXPECT_THROW(m::angular_error(filled(2, 2, 0, 1, 0), filled(3, 2, 0, 1, 0)), m::MetricError);
    EXPECT_THROW(m::angular_error(filled(2, 2, 0, 1, 0), filled(2, 2, 0, 1, 0, 0.0f)), m::MetricError);
}

// FLIP against the paper's stated properties. The colour constants are checked through
// black against white and green against blue, whose CIELAB values come from the CIE tables
// for the sRGB primaries (green L* 87.737, a* -86.185, b* 83.181; blue L* 32.303, a* 79.197,
// b* -107.864), not from the implementation.
TEST(ImageMetricsTest, FlipOfIdenticalImagesIsZero) {
    const auto a = pattern(40, 30, 1);
    for (float v : m::flip_map(a, a)) EXPECT_EQ(v, 0.0f);
    EXPECT_EQ(m::flip(a, a), 0.0);
}

TEST(ImageMetricsTest, FlipLiesInTheUnitInterval) {
    const auto a = pattern(48, 32, 1), b = pattern(48, 32, 2);
    const auto map = m::flip_map(a, b);
    for (float v : map) {
        EXPECT_GE(v, 0.0f);
        EXPECT_LE(v, 1.0f);
    }
    const double mean = m::flip(a, b);
    EXPECT_GT(mean, 0.05);
    EXPECT_LT(mean, 1.0);
    EXPECT_DOUBLE_EQ(m::flip(a, b), m::flip(b, a)) << "FLIP is symmetric in its two images";
}

TEST(ImageMetricsTest, FlipOfBlackAgainstWhiteFallsInThePapersTopRange) {
    // HyAB(black, white) = 100 (L* 0 against 100, no chroma); the largest difference, Hunt-
    // adjusted green against blue, sets cmax. 100^0.7 is above 0.4 cmax, so the error lands
    // in the top range (0.95, 1] that the remapping keeps for the largest differences.
    const double gl = 87.737, ga = -86.185 * gl / 100, gb = 83.181 * gl / 100;
    const double bl = 32.303, ba = 79.197 * bl / 100, bb = -107.864 * bl / 100;
    const double cmax = std::pow(std::abs(gl - bl) + std::hypot(ga - ba, gb - bb), 0.7);
    const double e = std::pow(100.0, 0.7);
    ASSERT_GT(e, 0.4 * cmax);
    const double expected = 0.95 + (e - 0.4 * cmax) / (cmax - 0.4 * cmax) * 0.05;
    const auto black = filled(32, 32, 0, 0, 0), white = filled(32, 32, 1, 1, 1);
    for (float v : m::flip_map(black, white)) EXPECT_NEAR(v, expected, 2e-4);
    EXPECT_GT(expected, 0.95);
    // Green against blue is the largest colour difference: exactly 1.
    const auto green = filled(16, 16, 0, 1, 0), blue = filled(16, 16, 0, 0, 1);
    for (float v : m::flip_map(green, blue)) EXPECT_NEAR(v, 1.0f, 1e-5);
}

TEST(ImageMetricsTest, FlipOfOnePixelIsSmallAndLocal) {
    const auto a = filled(64, 64, 0.5f, 0.5f, 0.5f);
    auto b = a;
    for (int c = 0; c < 3; ++c) b.at(32, 32)[c] = 1.0f;
    const auto map = m::flip_map(b, a);
    // At 67 pixels per degree the widest kernel reaches 10 pixels (the blue-yellow CSF's three
    // standard deviations) and the feature detectors 9: nothing beyond them may change.
    float peak = 0;
    for (uint32_t y = 0; y < 64; ++y)
        for (uint32_t x = 0; x < 64; ++x) {
            const float v = map[y * 64 + x];
            peak = std::max(peak, v);
            if (std::abs(int(x) - 32) > 10 || std::abs(int(y) - 32) > 10) {
                EXPECT_EQ(v, 0.0f) << x << "," << y;
            }
        }
    EXPECT_EQ(map[32 * 64 + 32], peak) << "the error peaks at the changed pixel";
    EXPECT_GT(peak, 0.05f);
    EXPECT_LT(m::flip(b, a), 0.01);
    // Seen from farther away (fewer pixels per degree) a single pixel is harder to see.
    EXPECT_LT(m::flip(b, a, 20.0), m::flip(b, a)) << "a one-pixel change must fade with viewing distance";
}

TEST(ImageMetricsTest, FlipGrowsWithTheChange) {
    const auto a = pattern(48, 48, 3);
    auto small = a, large = a, brighter = a;
    for (uint32_t y = 20; y < 28; ++y)
        for (uint32_t x = 20; x < 28; ++x)
            for (int c = 0; c < 3; ++c) {
                if (x < 22 && y < 22) small.at(x, y)[c] = 1.0f;
                large.at(x, y)[c] = 1.0f;
            }
    for (auto &v : brighter.pixels) v = std::min(1.0f, v * 1.3f);
    const double e_small = m::flip(small, a), e_large = m::flip(large, a);
    EXPECT_GT(e_small, 0);
    EXPECT_GT(e_large, e_small) << "8x8 changed pixels against 2x2";
    auto much_brighter = a;
    for (auto &v : much_brighter.pixels) v = std::min(1.0f, v * 1.8f);
    EXPECT_GT(m::flip(much_brighter, a), m::flip(brighter, a));
}

TEST(ImageMetricsTest, FlipDecodesDisplayEncodedImagesAndRefusesBadInput) {
    // Display-encoded mid grey (sRGB 0.5) is linear 0.214: the same colour either way.
    auto encoded = filled(16, 16, 0.5f, 0.5f, 0.5f);
    encoded.display_encoded = true;
    const float lin = static_cast<float>(std::pow((0.5 + 0.055) / 1.055, 2.4));
    const auto linear = filled(16, 16, lin, lin, lin);
    EXPECT_LT(m::flip(encoded, linear), 1e-5);
    EXPECT_GT(m::flip(filled(16, 16, 0.5f, 0.5f, 0.5f), linear), 0.1);
    auto poisoned = linear;
    poisoned.at(3, 3)[1] = std::numeric_limits<float>::infinity();
    EXPECT_TRUE(std::isnan(m::flip(poisoned, linear))) << "an Inf must not be clamped into a colour";
    EXPECT_THROW(m::flip(linear, filled(8, 16, 0, 0, 0)), m::MetricError);
    EXPECT_THROW(m::flip(linear, linear, 0.0), m::MetricError);
    EXPECT_TRUE(std::isnan(m::compare(poisoned, linear, 1.0).flip));
}

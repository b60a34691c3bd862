// The temporal error on synthetic frame sequences whose answers are worked out by hand.
#include "metrics/image_metrics.hpp"
#include "metrics/temporal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using atl::image::Image;
namespace m = atl::metrics;

namespace {

Image filled(uint32_t w, uint32_t h, float v) {
    Image im{w, h, {}};
    for (size_t k = 0; k < static_cast<size_t>(w) * h; ++k) im.pixels.insert(im.pixels.end(), {v, v, v, 1.0f});
    return im;
}

// A moving gradient: frame k of a camera pan, the true motion the metric must not count.
Image pan(uint32_t w, uint32_t h, int k) {
    Image im = filled(w, h, 0);
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c)
                im.at(x, y)[c] = 0.5f + 0.4f * std::sin(0.3f * (static_cast<float>(x) + 2.0f * k) + c + 0.1f * y);
    return im;
}

m::TemporalError run(const std::vector<Image> &test, const std::vector<Image> &ref, double threshold = 0.01) {
    m::TemporalAccumulator acc(threshold);
    for (size_t k = 0; k < test.size(); ++k) acc.add(test[k], ref[k]);
    return acc.result();
}

} // namespace

TEST(TemporalMetricsTest, ZeroForASequenceEqualToTheReference) {
    std::vector<Image> seq;
    for (int k = 0; k < 6; ++k) seq.push_back(pan(24, 16, k));
    const auto e = run(seq, seq);
    EXPECT_EQ(e.frames, 6u);
    EXPECT_EQ(e.mean, 0.0);
    EXPECT_EQ(e.p99, 0.0);
    EXPECT_EQ(e.max_jump, 0.0);
    EXPECT_EQ(e.flicker_share, 0.0);
}

TEST(TemporalMetricsTest, AConstantErrorIsNoTemporalError) {
    // A setting that is off by the same amount every frame has a still-frame error, but adds
    // nothing to the motion.
    std::vector<Image> ref, test;
    for (int k = 0; k < 5; ++k) {
        ref.push_back(pan(24, 16, k));
        test.push_back(ref.back());
        for (auto &v : test.back().pixels) v += 0.05f;
    }
    const auto e = run(test, ref);
    EXPECT_NEAR(e.mean, 0.0, 1e-6);
    EXPECT_NEAR(e.max_jump, 0.0, 1e-6);
    EXPECT_EQ(e.flicker_share, 0.0);
}

TEST(TemporalMetricsTest, AOneFramePopIsTheLargestJumpAndFlickers) {
    // Frame 3 of the setting is 0.2 brighter in a 4x4 block (16 of 384 pixels): the steps into
    // and out of frame 3 each carry 0.2 there and nothing elsewhere.
    std::vector<Image> ref, test;
    for (int k = 0; k < 6; ++k) {
        ref.push_back(pan(24, 16, k));
        test.push_back(ref.back());
    }
    for (uint32_t y = 4; y < 8; ++y)
        for (uint32_t x = 4; x < 8; ++x)
            for (int c = 0; c < 3; ++c) test[3].at(x, y)[c] += 0.2f;
    const auto e = run(test, ref);
    const double pixels = 24 * 16, steps = 5;
    EXPECT_NEAR(e.mean, 2 * 16 * 0.2 / (pixels * steps), 1e-6);
    EXPECT_NEAR(e.max_jump, 16 * 0.2 / pixels, 1e-6);
    // The steps into and out of the popped frame are equally large, up to rounding.
    EXPECT_TRUE(e.max_jump_frame == 3 || e.max_jump_frame == 4) << e.max_jump_frame;
    EXPECT_NEAR(e.p99, 0.2, 1e-6) << "32 of 1920 samples (1.7%) hold the pop";
    // The luminance step goes +0.2 then -0.2 at those 16 pixels: one flicker each, out of
    // 4 triples per pixel.
    EXPECT_NEAR(e.flicker_share, 16.0 / (pixels * 4), 1e-9);
    // Below the threshold the same pop is no flicker.
    EXPECT_EQ(run(test, ref, 0.25).flicker_share, 0.0);

    // A larger pop scores higher in every figure.
    for (uint32_t y = 4; y < 8; ++y)
        for (uint32_t x = 4; x < 8; ++x)
            for (int c = 0; c < 3; ++c) test[3].at(x, y)[c] += 0.2f;
    const auto bigger = run(test, ref);
    EXPECT_GT(bigger.mean, e.mean);
    EXPECT_GT(bigger.max_jump, e.max_jump);
    EXPECT_GT(bigger.p99, e.p99);
}

TEST(TemporalMetricsTest, ShortSequencesNaNAndMismatchesRefused) {
    const auto a = pan(8, 8, 0);
    auto e = run({a}, {a});
    EXPECT_TRUE(std::isnan(e.mean));
    EXPECT_TRUE(std::isnan(e.flicker_share));
    e = run({a, a}, {a, a});
    EXPECT_EQ(e.mean, 0.0);
    EXPECT_TRUE(std::isnan(e.flicker_share)) << "flicker needs three frames";
    auto nan = a;
    nan.at(1, 1)[0] = std::numeric_limits<float>::quiet_NaN();
    e = run({a, nan, a}, {a, a, a});
    EXPECT_TRUE(std::isnan(e.mean));
    EXPECT_TRUE(std::isnan(e.max_jump));
    m::TemporalAccumulator acc;
    EXPECT_THROW(acc.add(a, pan(8, 4, 0)), m::MetricError);
    acc.add(a, a);
    EXPECT_THROW(acc.add(pan(4, 4, 0), pan(4, 4, 0)), m::MetricError);
}

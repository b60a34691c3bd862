// The timing interval and the interval Pareto set, against values worked out by hand.
#include "metrics/timing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace m = atl::metrics;

TEST(TimingStatsTest, StudentQuantiles) {
    EXPECT_DOUBLE_EQ(m::student_t95(1), 12.706);
    EXPECT_DOUBLE_EQ(m::student_t95(10), 2.228);
    EXPECT_NEAR(m::student_t95(30), 2.042, 0.001);
    EXPECT_NEAR(m::student_t95(120), 1.980, 0.001);
    EXPECT_TRUE(std::isnan(m::student_t95(0)));
}

TEST(TimingStatsTest, RatioIntervalByHand) {
    // Log ratios ln 2 - ln 1.1, ln 2, ln 2 + ln 1.1 (ratios 2/1.1, 2, 2.2): mean ln 2, standard
    // deviation ln 1.1, so the interval is 2 * 1.1^(+-4.303 / sqrt 3).
    const auto r = m::ratio_interval({2 / 1.1, 4, 2.2 * 3}, {1, 2, 3});
    EXPECT_EQ(r.rounds, 3u);
    EXPECT_NEAR(r.ratio, 2, 1e-12);
    EXPECT_NEAR(r.low, 2 * std::pow(1.1, -4.303 / std::sqrt(3.0)), 1e-9);
    EXPECT_NEAR(r.high, 2 * std::pow(1.1, 4.303 / std::sqrt(3.0)), 1e-9);
    const auto one = m::ratio_interval({3}, {2});
    EXPECT_DOUBLE_EQ(one.ratio, 1.5);
    EXPECT_TRUE(std::isnan(one.low));
    EXPECT_TRUE(std::isnan(m::ratio_interval({1, 0}, {1, 1}).ratio)) << "a zero time is no measurement";
    EXPECT_TRUE(std::isnan(m::ratio_interval({1}, {1, 1}).ratio));
}

TEST(TimingStatsTest, ParetoCountsTimeOnlyBeyondTheIntervals) {
    // The sky's case: 1/16 is no faster than 1/8 within the noise, and worse: off the front.
    // With point times it would be on it (faster by 0.01).
    const std::vector<m::TimedPoint> pts = {
        {0.98, 1.02, 0.0},    // reference
        {0.60, 0.70, 0.001},  // clearly faster, some error
        {0.40, 0.50, 0.002},  // 1/8
        {0.39, 0.49, 0.004},  // 1/16: overlaps 1/8, worse
        {0.99, 1.10, 0.0005}, // no faster than the reference, worse: dominated
    };
    const auto front = m::pareto_front(pts);
    EXPECT_EQ(front, (std::vector<bool>{true, true, true, false, false}));
    std::vector<m::TimedPoint> points_only;
    for (const auto &p : pts) points_only.push_back({(p.low + p.high) / 2, (p.low + p.high) / 2, p.error});
    EXPECT_EQ(m::pareto_front(points_only), (std::vector<bool>{true, true, true, true, false}));
    // Equal points are all kept; NaN is never on the front.
    EXPECT_EQ(m::pareto_front(std::vector<m::TimedPoint>{{1, 2, 0}, {1, 2, 0}, {std::nan(""), 1, 0}}),
              (std::vector<bool>{true, true, false}));
}

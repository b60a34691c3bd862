// Run time that survives a noisy machine: a setting timed in rounds against the reference
// (one frame of each per round, their order alternating), reported as the ratio of the two
// with a confidence interval, and a Pareto set that counts a time difference only where the
// intervals separate.
#pragma once

#include <cstdint>
#include <vector>

namespace atl::metrics {

// The two-sided 95% quantile of Student's t distribution with `df` degrees of freedom
// (12.706 for 1, 1.960 in the limit); NaN for df = 0.
double student_t95(uint32_t df);

// The geometric mean of the per-round ratios setting[r] / reference[r], and the 95%
// confidence interval of it: exp(mean ± t s / sqrt(n)) over the log ratios (a ratio is
// symmetric in the log, and drift that slows both frames of a round cancels in it). Rounds
// with a non-positive or non-finite time are refused (NaN everywhere). One round gives the
// ratio with a NaN interval.
struct RatioInterval {
    double ratio = 0, low = 0, high = 0;
    uint32_t rounds = 0;
};
RatioInterval ratio_interval(const std::vector<double> &setting, const std::vector<double> &reference);

// Minimising time and error, where a time is an interval [low, high]: q beats p in time only
// when q.high < p.low, and is no slower when q.low <= p.high (the intervals overlap or q is
// lower). q dominates p when it is no slower, no worse in error, and better in one of the two.
// With low == high this is the ordinary Pareto set (image_metrics.hpp). NaN coordinates are never
// on the front and dominate nothing.
struct TimedPoint {
    double low = 0, high = 0, error = 0;
};
std::vector<bool> pareto_front(const std::vector<TimedPoint> &points);

} // namespace atl::metrics

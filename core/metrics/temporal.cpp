#include "metrics/temporal.hpp"

#include "metrics/image_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace atl::metrics {

TemporalAccumulator::TemporalAccumulator(double flicker_threshold) : threshold_(flicker_threshold) {}

void TemporalAccumulator::add(const image::Image &test, const image::Image &reference) {
    if (test.width != reference.width || test.height != reference.height ||
        (frames_ > 0 && (test.width != width_ || test.height != height_)))
        throw MetricError("temporal error: frame " + std::to_string(frames_) + " is " + std::to_string(test.width) +
                          "x" + std::to_string(test.height) + " against a reference of " +
                          std::to_string(reference.width) + "x" + std::to_string(reference.height) +
                          (frames_ > 0
                               ? " and earlier frames of " + std::to_string(width_) + "x" + std::to_string(height_)
                               : std::string()) +
                          "; render every frame of both sequences at one --size");
    width_ = test.width;
    height_ = test.height;
    const size_t n = static_cast<size_t>(width_) * height_;
    std::vector<float> cur_test(3 * n), cur_ref(3 * n);
    for (size_t t = 0; t < n; ++t)
        for (size_t c = 0; c < 3; ++c) {
            cur_test[3 * t + c] = test.pixels[4 * t + c];
            cur_ref[3 * t + c] = reference.pixels[4 * t + c];
        }
    if (frames_ > 0) {
        std::vector<float> step(n);
        double frame_sum = 0;
        for (size_t t = 0; t < n; ++t) {
            double abs_sum = 0, lum = 0;
            for (size_t c = 0; c < 3; ++c) {
                const double d = (static_cast<double>(cur_test[3 * t + c]) - prev_test_[3 * t + c]) -
                                 (static_cast<double>(cur_ref[3 * t + c]) - prev_ref_[3 * t + c]);
                abs_sum += std::abs(d);
                lum += d * (c == 0 ? 0.2126 : c == 1 ? 0.7152 : 0.0722);
            }
            const double e = abs_sum / 3;
            if (!std::isfinite(e)) broken_ = true;
            errors_.push_back(static_cast<float>(e));
            frame_sum += e;
            step[t] = static_cast<float>(lum);
            if (frames_ > 1) {
                const double before = prev_step_[t];
                ++flicker_pairs_;
                if (std::abs(before) > threshold_ && std::abs(lum) > threshold_ && (before < 0) != (lum < 0))
                    ++flicker_;
            }
        }
        sum_ += frame_sum;
        const double jump = frame_sum / static_cast<double>(n);
        if (jump > max_jump_) {
            max_jump_ = jump;
            max_jump_frame_ = frames_;
        }
        prev_step_ = std::move(step);
    }
    prev_test_ = std::move(cur_test);
    prev_ref_ = std::move(cur_ref);
    ++frames_;
}

TemporalError TemporalAccumulator::result() const {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    TemporalError r;
    r.frames = frames_;
    r.flicker_threshold = threshold_;
    r.flicker_share = flicker_pairs_ ? static_cast<double>(flicker_) / static_cast<double>(flicker_pairs_) : nan;
    if (frames_ < 2 || broken_) {
        r.mean = r.p99 = r.max_jump = nan;
        return r;
    }
    r.mean = sum_ / static_cast<double>(errors_.size());
    std::vector<float> sorted = errors_;
    // The nearest-rank 99th percentile: the smallest value at least 99% of the samples do not exceed.
    const size_t rank = static_cast<size_t>(std::ceil(0.99 * static_cast<double>(sorted.size())));
    const size_t at = rank == 0 ? 0 : rank - 1;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(at), sorted.end());
    r.p99 = sorted[at];
    r.max_jump = max_jump_;
    r.max_jump_frame = max_jump_frame_;
    return r;
}

} // namespace atl::metrics

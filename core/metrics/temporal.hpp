// Error in motion: what a setting adds to the frame-to-frame change of the reference sequence
// (popping, shimmer, flicker), from the frames of both rendered at the same times. Streaming,
// so a sweep keeps one previous frame of each sequence, not the sequences.
#pragma once

#include "image/image.hpp"

#include <cstdint>
#include <vector>

namespace atl::metrics {

// Per pixel p and frame k >= 1, the temporal error is
//   t_k(p) = mean over R, G, B of |(T_k(p) - T_{k-1}(p)) - (R_k(p) - R_{k-1}(p))|
// with T the setting's frames and R the reference's: the reference's own change (the true
// motion) cancels, and what is left is what the setting adds. Linear values, as read back.
struct TemporalError {
    uint64_t frames = 0;      // frames added
    double mean = 0, p99 = 0; // of t over every pixel and frame k >= 1; NaN with fewer than 2 frames
    // The popping figure: the largest mean of t_k over the pixels of one frame, and its k.
    double max_jump = 0;
    uint64_t max_jump_frame = 0;
    // Flicker: a pixel flickers at frame k when the luminance (Rec. 709 weights) of the temporal
    // difference (T_k - T_{k-1}) - (R_k - R_{k-1}) changes sign from k to k + 1 with both
    // steps larger than the threshold. The share of (pixel, k) pairs that flicker, over every
    // pixel and every k with a frame on both sides; NaN with fewer than 3 frames.
    double flicker_share = 0;
    double flicker_threshold = 0;
};

class TemporalAccumulator {
public:
    explicit TemporalAccumulator(double flicker_threshold = 0.01);
    // Frame k of both sequences, in order. Throws MetricError when the sizes differ from each
    // other or from the first frame's. A non-finite value makes mean, p99 and the jump NaN.
    void add(const image::Image &test, const image::Image &reference);
    TemporalError result() const;

private:
    double threshold_;
    uint32_t width_ = 0, height_ = 0;
    uint64_t frames_ = 0;
    std::vector<float> prev_test_, prev_ref_; // RGB of frame k - 1
    std::vector<float> prev_step_;            // luminance of the temporal difference at k - 1
    std::vector<float> errors_;               // t over every pixel and frame, for the percentile
    double sum_ = 0, max_jump_ = 0;
    uint64_t max_jump_frame_ = 0, flicker_ = 0, flicker_pairs_ = 0;
    bool broken_ = false;
};

} // namespace atl::metrics

// Image error metrics for the evaluation harness (`atoll sweep`, `atoll stress`), on linear
// float RGBA images as the host reads them back. Channels combine as the mean over R, G and B;
// alpha is ignored (every output so far is opaque, and alpha is never seen on screen).
#pragma once

#include "image/image.hpp"

#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

namespace atl::metrics {

class MetricError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// sqrt of the mean squared difference over every pixel's R, G and B. NaN when any compared
// value is not finite (a NaN must never read as a small error). Throws MetricError on a size
// mismatch.
double rmse(const image::Image &a, const image::Image &b);

// 20 log10(data_range / rmse) in dB; +inf for rmse 0, NaN for a NaN rmse.
double psnr(double rmse, double data_range);

// Mean SSIM (Wang, Bovik, Sheikh, Simoncelli 2004, and their ssim_index.m): 11x11 Gaussian
// window with sigma 1.5 normalised to sum 1, K1 = 0.01, K2 = 0.03, C = (K L)^2 with L the
// explicit data range, map over 'valid' window positions only (no padding, no downsampling),
// averaged; the result is the mean of the R, G and B means. Throws MetricError on a size
// mismatch, a non-positive data range, or an image smaller than 11x11.
double ssim(const image::Image &a, const image::Image &b, double data_range);

// Pixels with a NaN or an infinite value in any channel (alpha included: a NaN alpha poisons
// blending just as well), and the largest finite |value| of R, G and B (alpha is 1 in every
// opaque output, which would hide a colour bound below 1).
struct NonFinite {
    uint64_t nan_pixels = 0;
    uint64_t inf_pixels = 0;
    double max_abs = 0;
};
NonFinite count_non_finite(const image::Image &image);

struct Comparison {
    double rmse = 0, psnr = 0, ssim = 0, flip = 0;
};
// All four at once (FLIP at its default pixels per degree); SSIM and FLIP are NaN (not an
// exception) for an image with non-finite values.
Comparison compare(const image::Image &test, const image::Image &reference, double data_range);

// FLIP, the LDR variant (Andersson, Nilsson, Akenine-Moller, Oskarsson, Astrom and Fairchild,
// "FLIP: A Difference Evaluator for Alternating Images", HPG 2020): the per-pixel error a
// viewer sees when flipping between the two images, in [0, 1]. Colour: both images to the
// opponent space YCxCz, each channel filtered by its contrast sensitivity function at the
// viewing distance given as pixels per degree of visual angle, back to linear RGB clamped to
// the unit cube, Hunt-adjusted L*a*b*, HyAB distance raised to 0.7 and remapped (the lower
// 40% of the largest difference, green against blue, to [0, 0.95], the rest to [0.95, 1]).
// Features: edges (first derivative of a Gaussian) and points (second derivative) of the
// luminance, their largest difference scaled by 1/sqrt(2) and raised to 0.5. The error is
// colour^(1 - feature). Values are clamped to [0, 1] first (LDR); an image whose values are
// display-encoded (Image::display_encoded) is decoded from sRGB, any other is taken as
// linear. Borders repeat the edge pixel. A non-finite value makes the mean NaN. Throws
// MetricError on a size mismatch, an empty image or a non-positive pixels per degree.
// The default, 67.02 pixels per degree, is the paper's: a 0.7 m wide 3840-pixel monitor seen
// from 0.7 m.
constexpr double kFlipPixelsPerDegree = 0.7 * 3840 / 0.7 * 3.14159265358979323846 / 180;
std::vector<float> flip_map(const image::Image &test, const image::Image &reference,
                            double pixels_per_degree = kFlipPixelsPerDegree);
// The mean of flip_map over every pixel, the paper's pooled LDR-FLIP value.
double flip(const image::Image &test, const image::Image &reference, double pixels_per_degree = kFlipPixelsPerDegree);

// Angle in degrees between the RGB vectors of two images of unit vectors (normals written by a
// debug output, e.g. the terrain's terrain.normals), pixel by pixel; both vectors are
// normalised first, and the angle is atan2(|a x b|, a.b), accurate near 0 where acos is not.
// The REFERENCE's alpha sorts the pixels: >= 0.75 interior, in (0.25, 0.75) border, <= 0.25
// ignored (no vector there). A non-finite or zero vector in a sorted pixel makes its class's
// mean and max NaN: a broken normal must never read as a small error. A class with no pixels
// reports NaN too. Throws MetricError on a size mismatch or when no pixel is sorted.
struct AngleStats {
    double mean_deg = 0, max_deg = 0;
    uint64_t pixels = 0;
};
struct AngularError {
    AngleStats interior, border;
};
AngularError angular_error(const image::Image &test, const image::Image &reference);

// Minimising both coordinates (time, error): true for every point no other point dominates
// (no worse in both, better in one). Points with a NaN coordinate are never on the front and
// dominate nothing. Equal points are all kept.
std::vector<bool> pareto_front(const std::vector<std::pair<double, double>> &points);

} // namespace atl::metrics

#include "metrics/image_metrics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

namespace atl::metrics {
namespace {

constexpr int kTaps = 11;
constexpr double kSigma = 1.5, kK1 = 0.01, kK2 = 0.03;

void check_sizes(const image::Image &a, const image::Image &b, const char *metric) {
    if (a.width != b.width || a.height != b.height)
        throw MetricError(std::string(metric) + ": images differ in size (" + std::to_string(a.width) + "x" +
                          std::to_string(a.height) + " against " + std::to_string(b.width) + "x" +
                          std::to_string(b.height) + "); render both at one --size");
}

std::array<double, kTaps> gaussian_window() {
    std::array<double, kTaps> w{};
    double sum = 0;
    for (int k = 0; k < kTaps; ++k) {
        const double x = k - kTaps / 2;
        sum += w[k] = std::exp(-x * x / (2 * kSigma * kSigma));
    }
    for (double &v : w) v /= sum;
    return w;
}

// 'valid' separable filtering of one plane: out is (w - 10) x (h - 10).
std::vector<double> filter_valid(const std::vector<double> &in, uint32_t w, uint32_t h,
                                 const std::array<double, kTaps> &g) {
    const uint32_t ow = w - (kTaps - 1), oh = h - (kTaps - 1);
    std::vector<double> rows(static_cast<size_t>(ow) * h), out(static_cast<size_t>(ow) * oh);
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < ow; ++x) {
            double s = 0;
            for (int k = 0; k < kTaps; ++k) s += g[k] * in[static_cast<size_t>(y) * w + x + k];
            rows[static_cast<size_t>(y) * ow + x] = s;
        }
    for (uint32_t y = 0; y < oh; ++y)
        for (uint32_t x = 0; x < ow; ++x) {
            double s = 0;
            for (int k = 0; k < kTaps; ++k) s += g[k] * rows[static_cast<size_t>(y + k) * ow + x];
            out[static_cast<size_t>(y) * ow + x] = s;
        }
    return out;
}

} // namespace

double rmse(const image::Image &a, const image::Image &b) {
    check_sizes(a, b, "RMSE");
    const size_t texels = static_cast<size_t>(a.width) * a.height;
    if (texels == 0) throw MetricError("RMSE: the images are empty (0 pixels)");
    double sum = 0;
    for (size_t t = 0; t < texels; ++t)
        for (size_t c = 0; c < 3; ++c) {
            const double d = static_cast<double>(a.pixels[4 * t + c]) - b.pixels[4 * t + c];
            sum += d * d; // a NaN or Inf makes the sum NaN or Inf, which is what we want
        }
    const double r = std::sqrt(sum / static_cast<double>(texels * 3));
    return std::isfinite(r) ? r : std::numeric_limits<double>::quiet_NaN();
}

double psnr(double rmse, double data_range) {
    if (std::isnan(rmse)) return rmse;
    if (rmse == 0) return std::numeric_limits<double>::infinity();
    return 20.0 * std::log10(data_range / rmse);
}

double ssim(const image::Image &a, const image::Image &b, double data_range) {
    check_sizes(a, b, "SSIM");
    if (!(data_range > 0) || !std::isfinite(data_range))
        throw MetricError("SSIM: the data range must be a positive finite number, got " + std::to_string(data_range));
    if (a.width < kTaps || a.height < kTaps)
        throw MetricError("SSIM: images of " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                          " are smaller than the 11x11 window; render at least 11x11");
    const auto g = gaussian_window();
    const double c1 = (kK1 * data_range) * (kK1 * data_range), c2 = (kK2 * data_range) * (kK2 * data_range);
    const size_t texels = static_cast<size_t>(a.width) * a.height;
    double total = 0;
    for (size_t c = 0; c < 3; ++c) {
        std::vector<double> x(texels), y(texels), xx(texels), yy(texels), xy(texels);
        for (size_t t = 0; t < texels; ++t) {
            x[t] = a.pixels[4 * t + c];
            y[t] = b.pixels[4 * t + c];
            xx[t] = x[t] * x[t];
            yy[t] = y[t] * y[t];
            xy[t] = x[t] * y[t];
        }
        const auto mx = filter_valid(x, a.width, a.height, g), my = filter_valid(y, a.width, a.height, g);
        const auto sxx = filter_valid(xx, a.width, a.height, g), syy = filter_valid(yy, a.width, a.height, g);
        const auto sxy = filter_valid(xy, a.width, a.height, g);
        double sum = 0;
        for (size_t k = 0; k < mx.size(); ++k) {
            const double vx = sxx[k] - mx[k] * mx[k], vy = syy[k] - my[k] * my[k], cov = sxy[k] - mx[k] * my[k];
            sum += ((2 * mx[k] * my[k] + c1) * (2 * cov + c2)) /
                   ((mx[k] * mx[k] + my[k] * my[k] + c1) * (vx + vy + c2));
        }
        total += sum / static_cast<double>(mx.size());
    }
    return total / 3.0;
}

NonFinite count_non_finite(const image::Image &image) {
    NonFinite n;
    const size_t texels = static_cast<size_t>(image.width) * image.height;
    for (size_t t = 0; t < texels; ++t) {
        bool nan = false, inf = false;
        for (size_t c = 0; c < 4; ++c) {
            const float v = image.pixels[4 * t + c];
            if (std::isnan(v)) nan = true;
            else if (std::isinf(v)) inf = true;
            else if (c < 3) n.max_abs = std::max(n.max_abs, static_cast<double>(std::abs(v)));
        }
        n.nan_pixels += nan;
        n.inf_pixels += inf;
    }
    return n;
}

Comparison compare(const image::Image &test, const image::Image &reference, double data_range) {
    Comparison c;
    c.rmse = rmse(test, reference);
    c.psnr = psnr(c.rmse, data_range);
    c.ssim = ssim(test, reference, data_range);
    if (!std::isfinite(c.ssim)) c.ssim = std::numeric_limits<double>::quiet_NaN();
    return c;
}

std::vector<bool> pareto_front(const std::vector<std::pair<double, double>> &points) {
    std::vector<bool> front(points.size(), false);
    auto valid = [](const std::pair<double, double> &p) { return !std::isnan(p.first) && !std::isnan(p.second); };
    for (size_t i = 0; i < points.size(); ++i) {
        if (!valid(points[i])) continue;
        bool dominated = false;
        for (size_t j = 0; j < points.size() && !dominated; ++j) {
            if (j == i || !valid(points[j])) continue;
            const auto &p = points[i], &q = points[j];
            dominated = q.first <= p.first && q.second <= p.second && (q.first < p.first || q.second < p.second);
        }
        front[i] = !dominated;
    }
    return front;
}

AngularError angular_error(const image::Image &test, const image::Image &reference) {
    check_sizes(test, reference, "angular error");
    struct Sum {
        double total = 0, max = 0;
        uint64_t count = 0;
        bool broken = false;
    } sums[2]; // interior, border
    const size_t texels = static_cast<size_t>(test.width) * test.height;
    for (size_t t = 0; t < texels; ++t) {
        const float *a = &test.pixels[t * 4], *r = &reference.pixels[t * 4];
        const float alpha = r[3];
        if (!(alpha > 0.25f)) continue; // NaN alpha too: nothing says what that pixel is
        Sum &s = sums[alpha >= 0.75f ? 0 : 1];
        ++s.count;
        const double ax = a[0], ay = a[1], az = a[2], rx = r[0], ry = r[1], rz = r[2];
        const double la = std::sqrt(ax * ax + ay * ay + az * az), lr = std::sqrt(rx * rx + ry * ry + rz * rz);
        if (!std::isfinite(la) || !std::isfinite(lr) || la == 0 || lr == 0) {
            s.broken = true;
            continue;
        }
        const double cx = ay * rz - az * ry, cy = az * rx - ax * rz, cz = ax * ry - ay * rx;
        const double deg = std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), ax * rx + ay * ry + az * rz) *
                           (180.0 / 3.14159265358979323846);
        s.total += deg;
        s.max = std::max(s.max, deg);
    }
    if (sums[0].count + sums[1].count == 0)
        throw MetricError("angular error: no pixel of the reference has alpha above 0.25, so none holds a vector; "
                          "output a resource that marks its vectors in alpha (e.g. terrain.normals)");
    AngularError out;
    AngleStats *stats[2] = {&out.interior, &out.border};
    for (int k = 0; k < 2; ++k) {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        const bool empty = sums[k].count == 0, bad = sums[k].broken;
        stats[k]->pixels = sums[k].count;
        stats[k]->mean_deg = empty || bad ? nan : sums[k].total / double(sums[k].count);
        stats[k]->max_deg = empty || bad ? nan : sums[k].max;
    }
    return out;
}

} // namespace atl::metrics

#include "metrics/image_metrics.hpp"

#include "metrics/timing.hpp"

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
            sum +=
                ((2 * mx[k] * my[k] + c1) * (2 * cov + c2)) / ((mx[k] * mx[k] + my[k] * my[k] + c1) * (vx + vy + c2));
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
    c.flip = flip(test, reference);
    if (!std::isfinite(c.flip)) c.flip = std::numeric_limits<double>::quiet_NaN();
    return c;
}

namespace flipimpl {

constexpr double kPi = 3.14159265358979323846;
// D65 white of the sRGB primaries, the white point of both YCxCz and L*a*b*.
constexpr double kWhite[3] = {0.950428545, 1.0, 1.088900371};

using Plane = std::vector<float>;

struct Planes {
    uint32_t w = 0, h = 0;
    Plane c[3];
};

double srgb_to_linear(double v) { return v > 0.04045 ? std::pow((v + 0.055) / 1.055, 2.4) : v / 12.92; }

void linear_to_xyz(const double rgb[3], double xyz[3]) {
    xyz[0] = 0.4123908 * rgb[0] + 0.3575843 * rgb[1] + 0.1804808 * rgb[2];
    xyz[1] = 0.2126390 * rgb[0] + 0.7151687 * rgb[1] + 0.0721923 * rgb[2];
    xyz[2] = 0.0193308 * rgb[0] + 0.1191948 * rgb[1] + 0.9505322 * rgb[2];
}

void xyz_to_linear(const double xyz[3], double rgb[3]) {
    rgb[0] = 3.2409699 * xyz[0] - 1.5373832 * xyz[1] - 0.4986108 * xyz[2];
    rgb[1] = -0.9692436 * xyz[0] + 1.8759675 * xyz[1] + 0.0415551 * xyz[2];
    rgb[2] = 0.0556301 * xyz[0] - 0.2039770 * xyz[1] + 1.0569715 * xyz[2];
}

// CIE L*a*b* of a linear RGB colour, with the Hunt effect: chroma fades with lightness, so a
// and b are scaled by L/100.
void hunt_lab(const double rgb[3], double lab[3]) {
    double xyz[3];
    linear_to_xyz(rgb, xyz);
    constexpr double d = 6.0 / 29;
    double f[3];
    for (int k = 0; k < 3; ++k) {
        const double t = xyz[k] / kWhite[k];
        f[k] = t > d * d * d ? std::cbrt(t) : t / (3 * d * d) + 4.0 / 29;
    }
    lab[0] = 116 * f[1] - 16;
    lab[1] = 0.01 * lab[0] * 500 * (f[0] - f[1]);
    lab[2] = 0.01 * lab[0] * 200 * (f[1] - f[2]);
}

double hyab(const double a[3], const double b[3]) {
    return std::abs(a[0] - b[0]) + std::hypot(a[1] - b[1], a[2] - b[2]);
}

// Linear RGB in [0, 1] to YCxCz, the linearised CIELAB the contrast sensitivity functions are
// defined in.
Planes to_ycxcz(const image::Image &im) {
    Planes p{im.width, im.height, {}};
    const size_t n = static_cast<size_t>(im.width) * im.height;
    for (auto &c : p.c) c.resize(n);
    for (size_t t = 0; t < n; ++t) {
        double rgb[3], xyz[3];
        for (int k = 0; k < 3; ++k) {
            const double v = im.pixels[4 * t + k];
            // A non-finite value must not be clamped into a colour: it poisons the error as NaN.
            const double c =
                std::isfinite(v) ? std::min(1.0, std::max(0.0, v)) : std::numeric_limits<double>::quiet_NaN();
            rgb[k] = im.display_encoded ? srgb_to_linear(c) : c;
        }
        linear_to_xyz(rgb, xyz);
        const double y = xyz[1] / kWhite[1];
        p.c[0][t] = static_cast<float>(116 * y - 16);
        p.c[1][t] = static_cast<float>(500 * (xyz[0] / kWhite[0] - y));
        p.c[2][t] = static_cast<float>(200 * (y - xyz[2] / kWhite[2]));
    }
    return p;
}

// Separable convolution of a plane with kernels kx (along x) and ky (along y), both of odd
// length, edge pixels repeated.
Plane convolve(const Plane &in, uint32_t w, uint32_t h, const std::vector<double> &kx, const std::vector<double> &ky) {
    const int rx = static_cast<int>(kx.size() / 2), ry = static_cast<int>(ky.size() / 2);
    Plane tmp(in.size()), out(in.size());
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            double s = 0;
            for (int k = -rx; k <= rx; ++k) {
                const int xx = std::clamp(static_cast<int>(x) + k, 0, static_cast<int>(w) - 1);
                s += kx[k + rx] * in[static_cast<size_t>(y) * w + xx];
            }
            tmp[static_cast<size_t>(y) * w + x] = static_cast<float>(s);
        }
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            double s = 0;
            for (int k = -ry; k <= ry; ++k) {
                const int yy = std::clamp(static_cast<int>(y) + k, 0, static_cast<int>(h) - 1);
                s += ky[k + ry] * tmp[static_cast<size_t>(yy) * w + x];
            }
            out[static_cast<size_t>(y) * w + x] = static_cast<float>(s);
        }
    return out;
}

// The contrast sensitivity functions as spatial kernels: a sum of at most two Gaussians
// a sqrt(pi/b) exp(-pi^2 r^2 / b), r in degrees, normalised to sum 1 over the square window.
// Each Gaussian is separable, so a channel is filtered as the weighted sum of one separable
// convolution per term. The window's radius is three standard deviations of the widest
// Gaussian of all channels (b = 0.04), the same for the three.
struct CsfTerm {
    double weight;
    std::vector<double> taps; // 1D, sum of the 2D kernel is weight * (sum taps)^2
};

std::vector<CsfTerm> csf(int channel, double ppd) {
    struct AB {
        double a, b;
    };
    static const std::vector<AB> terms[3] = {{{1, 0.0047}}, {{1, 0.0053}}, {{34.1, 0.04}, {13.5, 0.025}}};
    const int r = static_cast<int>(std::ceil(3 * std::sqrt(0.04 / (2 * kPi * kPi)) * ppd));
    std::vector<CsfTerm> out;
    double total = 0;
    for (const auto &[a, b] : terms[channel]) {
        CsfTerm t{a * std::sqrt(kPi / b), {}};
        double sum = 0;
        for (int k = -r; k <= r; ++k) {
            const double x = k / ppd;
            sum += t.taps.emplace_back(std::exp(-kPi * kPi * x * x / b));
        }
        total += t.weight * sum * sum;
        out.push_back(std::move(t));
    }
    for (auto &t : out) t.weight /= total;
    return out;
}

// CSF-filtered colours as Hunt-adjusted L*a*b*, after the clamp to linear RGB's unit cube.
Planes filtered_lab(const Planes &ycxcz, const std::vector<CsfTerm> (&kernels)[3]) {
    Planes f{ycxcz.w, ycxcz.h, {}};
    for (int c = 0; c < 3; ++c) {
        f.c[c].assign(ycxcz.c[c].size(), 0.0f);
        for (const auto &t : kernels[c]) {
            const auto part = convolve(ycxcz.c[c], ycxcz.w, ycxcz.h, t.taps, t.taps);
            for (size_t k = 0; k < part.size(); ++k) f.c[c][k] += static_cast<float>(t.weight * part[k]);
        }
    }
    for (size_t t = 0; t < f.c[0].size(); ++t) {
        const double y = (f.c[0][t] + 16) / 116.0;
        const double xyz[3] = {(y + f.c[1][t] / 500.0) * kWhite[0], y * kWhite[1], (y - f.c[2][t] / 200.0) * kWhite[2]};
        double rgb[3], lab[3];
        xyz_to_linear(xyz, rgb);
        for (double &v : rgb) v = std::isnan(v) ? v : std::min(1.0, std::max(0.0, v));
        hunt_lab(rgb, lab);
        for (int c = 0; c < 3; ++c) f.c[c][t] = static_cast<float>(lab[c]);
    }
    return f;
}

// Edge (first derivative of a Gaussian) or point (second derivative) detector, 1D; the
// positive weights normalised to sum 1 and the negative ones to -1. The standard deviation
// is half the 0.082 degrees from peak to trough of the eye's edge detector.
std::vector<double> feature_kernel(bool edge, double sd) {
    const int r = static_cast<int>(std::ceil(3 * sd));
    std::vector<double> k;
    double pos = 0, neg = 0;
    for (int x = -r; x <= r; ++x) {
        const double g = std::exp(-x * x / (2 * sd * sd));
        const double v = edge ? -x * g : (x * x / (sd * sd) - 1) * g;
        (v > 0 ? pos : neg) += v;
        k.push_back(v);
    }
    for (double &v : k) v = v > 0 ? v / pos : v < 0 ? v / -neg : 0;
    return k;
}

std::vector<double> gaussian_kernel(double sd) {
    const int r = static_cast<int>(std::ceil(3 * sd));
    std::vector<double> k;
    double sum = 0;
    for (int x = -r; x <= r; ++x) sum += k.emplace_back(std::exp(-x * x / (2 * sd * sd)));
    for (double &v : k) v /= sum;
    return k;
}

// Magnitude of the edge and point responses of the normalised luminance Y/Yn.
std::pair<Plane, Plane> features(const Plane &ycxcz_y, uint32_t w, uint32_t h, double ppd) {
    const double sd = 0.5 * 0.082 * ppd;
    Plane y(ycxcz_y.size());
    for (size_t k = 0; k < y.size(); ++k) y[k] = (ycxcz_y[k] + 16) / 116.0f;
    const auto g = gaussian_kernel(sd);
    std::pair<Plane, Plane> out;
    for (bool edge : {true, false}) {
        const auto d = feature_kernel(edge, sd);
        const auto fx = convolve(y, w, h, d, g), fy = convolve(y, w, h, g, d);
        Plane m(y.size());
        for (size_t k = 0; k < m.size(); ++k) m[k] = std::hypot(fx[k], fy[k]);
        (edge ? out.first : out.second) = std::move(m);
    }
    return out;
}

} // namespace flipimpl

std::vector<float> flip_map(const image::Image &test, const image::Image &reference, double pixels_per_degree) {
    using namespace flipimpl;
    check_sizes(test, reference, "FLIP");
    if (test.width == 0 || test.height == 0) throw MetricError("FLIP: the images are empty (0 pixels)");
    if (!(pixels_per_degree > 0) || !std::isfinite(pixels_per_degree))
        throw MetricError("FLIP: pixels per degree must be a positive finite number, got " +
                          std::to_string(pixels_per_degree));
    const uint32_t w = test.width, h = test.height;
    const std::vector<CsfTerm> kernels[3] = {csf(0, pixels_per_degree), csf(1, pixels_per_degree),
                                             csf(2, pixels_per_degree)};
    const auto ycc_t = to_ycxcz(test), ycc_r = to_ycxcz(reference);
    const auto lab_t = filtered_lab(ycc_t, kernels), lab_r = filtered_lab(ycc_r, kernels);
    const auto [edge_t, point_t] = features(ycc_t.c[0], w, h, pixels_per_degree);
    const auto [edge_r, point_r] = features(ycc_r.c[0], w, h, pixels_per_degree);

    constexpr double qc = 0.7, qf = 0.5, pc = 0.4, pt = 0.95;
    double green[3], blue[3];
    const double g_rgb[3] = {0, 1, 0}, b_rgb[3] = {0, 0, 1};
    hunt_lab(g_rgb, green);
    hunt_lab(b_rgb, blue);
    const double cmax = std::pow(hyab(green, blue), qc);
    std::vector<float> out(static_cast<size_t>(w) * h);
    for (size_t k = 0; k < out.size(); ++k) {
        const double a[3] = {lab_t.c[0][k], lab_t.c[1][k], lab_t.c[2][k]};
        const double b[3] = {lab_r.c[0][k], lab_r.c[1][k], lab_r.c[2][k]};
        const double e = std::pow(hyab(a, b), qc);
        const double colour =
            e < pc * cmax ? pt / (pc * cmax) * e : pt + (e - pc * cmax) / (cmax - pc * cmax) * (1 - pt);
        const double df = std::max(std::abs(edge_t[k] - edge_r[k]), std::abs(point_t[k] - point_r[k]));
        const double feature = std::pow(df / std::sqrt(2.0), qf);
        out[k] = static_cast<float>(std::pow(colour, 1 - feature));
    }
    return out;
}

double flip(const image::Image &test, const image::Image &reference, double pixels_per_degree) {
    const auto map = flip_map(test, reference, pixels_per_degree);
    double sum = 0;
    for (float v : map) sum += v;
    return sum / static_cast<double>(map.size());
}

std::vector<bool> pareto_front(const std::vector<std::pair<double, double>> &points) {
    std::vector<TimedPoint> timed;
    for (const auto &[time, error] : points) timed.push_back({time, time, error});
    return pareto_front(timed);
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

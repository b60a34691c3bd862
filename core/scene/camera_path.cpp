#include "scene/camera_path.hpp"

#include <algorithm>
#include <cmath>

namespace atl::scene {
namespace {

using Vec = std::array<double, 3>;

Vec of(const std::array<float, 3> &v) { return {v[0], v[1], v[2]}; }

std::array<float, 3> to_float(const Vec &v) {
    return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
}

// Tangent (units per second) of one coordinate track at key i. Without loop the end keys use
// their one neighbour, as if the end key were doubled (the usual clamped Catmull-Rom end).
template <class Get>
Vec tangent(const CameraPath &p, size_t i, Get get) {
    const auto &k = p.keys;
    const size_t n = k.size();
    size_t before = i, after = i;
    double t_before = k[i].time, t_after = k[i].time;
    if (i > 0) {
        before = i - 1;
        t_before = k[before].time;
    } else if (p.loop) {
        before = n - 2; // the last key repeats the first, so the first's predecessor is n - 2
        t_before = k[0].time - (k[n - 1].time - k[n - 2].time);
    }
    if (i + 1 < n) {
        after = i + 1;
        t_after = k[after].time;
    } else if (p.loop) {
        after = 1;
        t_after = k[n - 1].time + (k[1].time - k[0].time);
    }
    const Vec a = of(get(k[before])), b = of(get(k[after]));
    const double dt = t_after - t_before;
    return {(b[0] - a[0]) / dt, (b[1] - a[1]) / dt, (b[2] - a[2]) / dt};
}

template <class Get>
std::array<float, 3> track(const CameraPath &p, size_t i, double s, Get get) {
    const Vec a = of(get(p.keys[i])), b = of(get(p.keys[i + 1]));
    Vec out;
    if (p.interpolation == Interpolation::linear) {
        for (int c = 0; c < 3; ++c) out[c] = a[c] + (b[c] - a[c]) * s;
        return to_float(out);
    }
    const double h = p.keys[i + 1].time - p.keys[i].time;
    const Vec ma = tangent(p, i, get), mb = tangent(p, i + 1, get);
    const double s2 = s * s, s3 = s2 * s;
    const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    for (int c = 0; c < 3; ++c) out[c] = h00 * a[c] + h10 * h * ma[c] + h01 * b[c] + h11 * h * mb[c];
    return to_float(out);
}

} // namespace

Pose sample(const CameraPath &p, double time) {
    const auto &k = p.keys;
    if (k.empty()) return {};
    if (k.size() == 1 || !std::isfinite(time)) return {k.front().position, k.front().target};
    const double first = k.front().time, last = k.back().time;
    if (p.loop) {
        const double period = last - first;
        time = first + std::fmod(time - first, period);
        if (time < first) time += period;
    }
    if (time <= first) return {k.front().position, k.front().target};
    if (time >= last) return {k.back().position, k.back().target};
    // The segment [k[i].time, k[i+1].time) holding `time`.
    const auto next =
        std::upper_bound(k.begin(), k.end(), time, [](double t, const CameraKey &key) { return t < key.time; });
    const size_t i = static_cast<size_t>(next - k.begin()) - 1;
    if (time == k[i].time) return {k[i].position, k[i].target};
    const double s = (time - k[i].time) / (k[i + 1].time - k[i].time);
    return {track(p, i, s, [](const CameraKey &key) { return key.position; }),
            track(p, i, s, [](const CameraKey &key) { return key.target; })};
}

} // namespace atl::scene

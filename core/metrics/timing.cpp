#include "metrics/timing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace atl::metrics {

double student_t95(uint32_t df) {
    static const double table[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                                   2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086};
    if (df == 0) return std::numeric_limits<double>::quiet_NaN();
    if (df <= 20) return table[df - 1];
    // Cornish-Fisher expansion about the normal quantile: within 0.001 of the table above 20.
    const double z = 1.959964, n = df;
    return z + (z * z * z + z) / (4 * n) + (5 * std::pow(z, 5) + 16 * z * z * z + 3 * z) / (96 * n * n);
}

RatioInterval ratio_interval(const std::vector<double> &setting, const std::vector<double> &reference) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    RatioInterval r{nan, nan, nan, static_cast<uint32_t>(std::min(setting.size(), reference.size()))};
    if (setting.size() != reference.size() || setting.empty()) return r;
    std::vector<double> logs;
    for (size_t k = 0; k < setting.size(); ++k) {
        if (!(setting[k] > 0) || !(reference[k] > 0) || !std::isfinite(setting[k]) || !std::isfinite(reference[k]))
            return r;
        logs.push_back(std::log(setting[k] / reference[k]));
    }
    double mean = 0;
    for (double v : logs) mean += v;
    mean /= static_cast<double>(logs.size());
    r.ratio = std::exp(mean);
    if (logs.size() < 2) return r;
    double var = 0;
    for (double v : logs) var += (v - mean) * (v - mean);
    var /= static_cast<double>(logs.size() - 1);
    const double half =
        student_t95(static_cast<uint32_t>(logs.size() - 1)) * std::sqrt(var / static_cast<double>(logs.size()));
    r.low = std::exp(mean - half);
    r.high = std::exp(mean + half);
    return r;
}

std::vector<bool> pareto_front(const std::vector<TimedPoint> &points) {
    std::vector<bool> front(points.size(), false);
    auto valid = [](const TimedPoint &p) { return !std::isnan(p.low) && !std::isnan(p.high) && !std::isnan(p.error); };
    for (size_t i = 0; i < points.size(); ++i) {
        if (!valid(points[i])) continue;
        bool dominated = false;
        for (size_t j = 0; j < points.size() && !dominated; ++j) {
            if (j == i || !valid(points[j])) continue;
            const auto &p = points[i], &q = points[j];
            const bool faster = q.high < p.low, no_slower = q.low <= p.high;
            dominated = no_slower && q.error <= p.error && (faster || q.error < p.error);
        }
        front[i] = !dominated;
    }
    return front;
}

} // namespace atl::metrics

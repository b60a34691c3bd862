// The water's surface math on the CPU: shaders/water_math.glsl compiled as C++ (the code the
// vertex shader runs), and the generation of the wave sets the GPU reads, so tests and the
// README's measurements evaluate exactly what is drawn.
#pragma once

#include "atoll/glsl.hpp"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace atl::water {
namespace glsl {
using namespace glm;
using atl::glsl::safe_normalize;
using atl::glsl::saturate;
#define ATOLL_FN inline
#include "shaders/water_math.glsl"
#undef ATOLL_FN
} // namespace glsl

constexpr double k_tau = 6.283185307179586;
constexpr double k_gravity = 9.81;

// A seeded stream of uniform numbers in [0, 1): the same on every platform (no <random>
// distributions, whose output is implementation-defined).
class Random {
public:
    explicit Random(uint32_t seed) : state_(uint64_t(seed) * 0x9e3779b97f4a7c15ull + 1) {}
    double next() {
        state_ = state_ * 6364136223846793005ull + 1442695040888963407ull;
        return double(state_ >> 11) * (1.0 / 9007199254740992.0);
    }

private:
    uint64_t state_;
};

// What a Gerstner wave set is generated from (GPU Gems 1 ch. 1: wavelengths around a median,
// directions around the wind, amplitude proportional to wavelength).
struct GerstnerSettings {
    int count = 4;
    double wavelength = 8.0;         // median, world units
    double amplitude = 0.15;         // of a median wave in a set of one; divided by sqrt(count)
    double steepness = 0.6;          // sum over the waves of Q k A: 1 is the self-intersection limit
    double direction_degrees = 30.0; // wind, around +y (0 = +x, 90 = +z)
    double spread_degrees = 40.0;
    double repeat_period = 120.0; // seconds after which the whole set repeats exactly
    uint32_t seed = 1;
};

// One wave before its phase is taken at a time.
struct Wave {
    glm::vec2 direction;
    double k, amplitude, q;
    double cycles; // whole cycles per repeat period: omega = 2 pi cycles / repeat_period
    double phase0; // in cycles
};

inline std::vector<Wave> gerstner_waves(const GerstnerSettings &s) {
    std::vector<Wave> waves;
    Random random(s.seed);
    const double norm = s.count > 0 ? 1.0 / std::sqrt(double(s.count)) : 0.0;
    for (int i = 0; i < s.count; ++i) {
        Wave w{};
        const double lambda = s.wavelength * std::exp2(2.0 * random.next() - 1.0); // median / 2 .. 2 median
        const double angle = (s.direction_degrees + s.spread_degrees * (2.0 * random.next() - 1.0)) * k_tau / 360.0;
        w.direction = glm::vec2(float(std::cos(angle)), float(std::sin(angle)));
        w.k = k_tau / lambda;
        w.amplitude = s.amplitude * norm * lambda / s.wavelength;
        // Each wave takes an equal share of the steepness, so the sum of Q k A is exactly it.
        const double ka = w.k * w.amplitude;
        w.q = ka > 0 ? s.steepness / (ka * double(s.count)) : 0.0;
        // Deep-water dispersion omega = sqrt(g k), rounded to whole cycles per repeat period, so
        // the set repeats exactly and t and t + period give the same surface.
        w.cycles = std::max(1.0, std::round(std::sqrt(k_gravity * w.k) * s.repeat_period / k_tau));
        w.phase0 = random.next();
        waves.push_back(w);
    }
    return waves;
}

// The phase omega t + phase0 wrapped to [0, 2 pi), computed in double: a float time would lose
// the fraction of a cycle after hours (at t = 1e6 s a float resolves 0.06 s).
inline double wrapped_phase(const Wave &w, double time, double repeat_period) {
    double c = time / repeat_period;
    c -= std::floor(c);
    double x = w.cycles * c + w.phase0;
    x -= std::floor(x);
    return k_tau * x;
}

// The two vec4s per wave that water.vert reads (see gerstner_theta in water_math.glsl).
inline void pack_gerstner(const std::vector<Wave> &waves, double time, double repeat_period,
                          std::vector<glm::vec4> &out) {
    out.clear();
    for (const auto &w : waves) {
        out.emplace_back(w.direction.x, w.direction.y, float(w.k), float(w.amplitude));
        out.emplace_back(float(w.q), float(wrapped_phase(w, time, repeat_period)), 0.0f, 0.0f);
    }
}

// The reference scene's two heightmaps as sums of `count` cosines each, tileable over `tile` world units
// (whole cycles per tile), each scaled to the root-mean-square height `height` (sum a^2 / 2 =
// height^2), so the two have the same variance and the blend's loss of it mid-cycle is the
// blend's alone.
inline std::vector<glm::vec4> blend_heightmaps(int count, double tile, double height, uint32_t seed) {
    std::vector<glm::vec4> out;
    Random random(seed ^ 0x5eedu);
    for (int map = 0; map < 2; ++map) {
        std::vector<glm::vec4> terms;
        double sum = 0;
        std::vector<std::pair<int, int>> used;
        for (int i = 0; i < count; ++i) {
            // Distinct wave vectors, none the opposite of another (cos is even): terms that
            // coincide would interfere and give the two maps unequal variances.
            int mx = 0, mz = 0;
            for (;;) {
                mx = int(std::floor(random.next() * 13.0)) - 6, mz = int(std::floor(random.next() * 13.0)) - 6;
                if (mx < 0 || (mx == 0 && mz <= 0)) mx = -mx, mz = -mz;
                if ((mx != 0 || mz != 0) && std::find(used.begin(), used.end(), std::make_pair(mx, mz)) == used.end())
                    break;
            }
            used.emplace_back(mx, mz);
            const double m = std::max(1.0, std::sqrt(double(mx * mx + mz * mz)));
            const double a = 1.0 / m; // longer waves carry more height, as in a natural spectrum
            terms.emplace_back(float(k_tau * mx / tile), float(k_tau * mz / tile), float(a),
                               float(k_tau * random.next()));
            sum += a * a;
        }
        for (auto &t : terms) t.z = float(t.z * height / std::sqrt(0.5 * sum));
        out.insert(out.end(), terms.begin(), terms.end());
    }
    return out;
}

// The reference scene's t: 0 -> 1 -> 0 over one period, from a time in double.
// The largest |h| of either heightmap: the sum of its amplitudes.
inline double heightmaps_peak(const std::vector<glm::vec4> &maps) {
    double peak[2] = {0, 0};
    for (size_t i = 0; i < maps.size(); ++i) peak[i >= maps.size() / 2] += std::abs(double(maps[i].z));
    return std::max(peak[0], peak[1]);
}

inline double blend_t(double time, double period) {
    double c = time / period;
    c -= std::floor(c);
    return 1.0 - std::abs(2.0 * c - 1.0);
}

} // namespace atl::water

// The water's surface math on the CPU (shaders/water_math.glsl compiled as C++): exact
// derivatives against differences, the steepness sum, phase wrapping at late times, the seed's
// ping-pong t, and the two measurements the README reports: the finite-difference normal's
// angular error per grid resolution and the blend's height variance over a cycle.
#include "water_math.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace atl::water;
namespace g = atl::water::glsl;

namespace {

glm::vec3 gerstner_point(const std::vector<glm::vec4> &w, glm::vec2 p) {
    glm::vec3 q(p.x, 0, p.y);
    for (size_t i = 0; i + 1 < w.size(); i += 2) q += g::gerstner_offset(p, w[i], w[i + 1]);
    return q;
}
glm::vec3 gerstner_normal(const std::vector<glm::vec4> &w, glm::vec2 p) {
    glm::vec3 dx(1, 0, 0), dz(0, 0, 1);
    for (size_t i = 0; i + 1 < w.size(); i += 2) {
        dx += g::gerstner_dpdx(p, w[i], w[i + 1]);
        dz += g::gerstner_dpdz(p, w[i], w[i + 1]);
    }
    return g::surface_normal(dx, dz);
}
// The seed's normal over spacing d, as water.vert computes it under WATER_FINITE_DIFFERENCES.
glm::vec3 gerstner_normal_fd(const std::vector<glm::vec4> &w, glm::vec2 p, float d) {
    return g::surface_normal(gerstner_point(w, p + glm::vec2(d, 0)) - gerstner_point(w, p - glm::vec2(d, 0)),
                             gerstner_point(w, p + glm::vec2(0, d)) - gerstner_point(w, p - glm::vec2(0, d)));
}

struct Blend {
    std::vector<glm::vec4> maps;
    float t = 0.5f, amin = 1, amax = 30, inv_cell = 1;
    uint32_t seed = 1;
    glm::vec3 field(glm::vec2 p) const {
        glm::vec3 m0(0), m1(0);
        const size_t n = maps.size() / 2;
        for (size_t i = 0; i < n; ++i) m0 += g::cosine_term(p, maps[i]), m1 += g::cosine_term(p, maps[n + i]);
        const glm::vec3 a = g::lattice_noise(p * inv_cell, seed);
        return g::blend_height(
            m0, m1, t,
            glm::vec3(amin + (amax - amin) * a.x, (amax - amin) * inv_cell * a.y, (amax - amin) * inv_cell * a.z));
    }
    glm::vec3 normal_fd(glm::vec2 p, float d) const {
        return g::height_normal_fd(field(p - glm::vec2(d, 0)).x, field(p + glm::vec2(d, 0)).x,
                                   field(p - glm::vec2(0, d)).x, field(p + glm::vec2(0, d)).x, d);
    }
};

double angle_deg(glm::vec3 a, glm::vec3 b) {
    const glm::dvec3 x(a), y(b);
    return std::atan2(glm::length(glm::cross(x, y)), glm::dot(x, y)) * 180.0 / 3.141592653589793;
}

GerstnerSettings scene_waves() { // scenes/water.json
    GerstnerSettings s;
    s.count = 4, s.wavelength = 6, s.amplitude = 0.12, s.steepness = 0.6;
    return s;
}

} // namespace

TEST(WaterMathTest, GerstnerDerivativesMatchDifferences) {
    std::vector<glm::vec4> w;
    pack_gerstner(gerstner_waves(scene_waves()), 3.25, 120.0, w);
    for (float x : {-7.3f, 0.0f, 2.5f, 11.0f})
        for (float z : {-3.1f, 0.4f, 9.9f}) {
            const glm::vec2 p(x, z);
            const float h = 1e-2f;
            const glm::vec3 fd = gerstner_normal_fd(w, p, h), exact = gerstner_normal(w, p);
            EXPECT_LT(angle_deg(fd, exact), 0.05) << x << "," << z;
        }
}

TEST(WaterMathTest, SteepnessIsTheSumOfQkA) {
    for (int count : {1, 4, 37}) {
        auto s = scene_waves();
        s.count = count, s.steepness = 0.8;
        double sum = 0;
        for (const auto &w : gerstner_waves(s)) sum += w.q * w.k * w.amplitude;
        EXPECT_NEAR(sum, 0.8, 1e-12) << count;
    }
    auto s = scene_waves();
    s.amplitude = 0;
    for (const auto &w : gerstner_waves(s)) EXPECT_EQ(w.q, 0.0) << "no amplitude: no horizontal motion, not 0/0";
    EXPECT_TRUE(gerstner_waves(GerstnerSettings{0}).empty());
}

// At the limit one wave's crest is a cusp: dP/dx vanishes there and the normal is defined to be up.
TEST(WaterMathTest, NormalAtTheLimitIsFinite) {
    GerstnerSettings s;
    s.count = 1, s.steepness = 1, s.spread_degrees = 0, s.direction_degrees = 0;
    std::vector<glm::vec4> w;
    pack_gerstner(gerstner_waves(s), 0.0, 120.0, w);
    for (int i = 0; i <= 1000; ++i) {
        const glm::vec3 n = gerstner_normal(w, glm::vec2(0.016f * float(i), 0.0f));
        ASSERT_TRUE(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z)) << i;
        ASSERT_GE(n.y, 0.0f);
        ASSERT_NEAR(glm::length(n), 1.0f, 1e-5f);
    }
}

TEST(WaterMathTest, PhasesWrapInDoubleAndRepeat) {
    const auto s = scene_waves();
    const auto waves = gerstner_waves(s);
    for (double t : {0.0, 1e6, 1e9}) {
        for (const auto &w : waves) {
            const double a = wrapped_phase(w, t, s.repeat_period),
                         b = wrapped_phase(w, t + s.repeat_period, s.repeat_period);
            EXPECT_GE(a, 0.0);
            EXPECT_LT(a, k_tau);
            EXPECT_LT(std::min(std::abs(a - b), k_tau - std::abs(a - b)), 1e-5) << t;
        }
    }
    // What the wrap saves: omega * float(t) at t = 1e6 is off by a sizeable part of a cycle.
    const auto &w = waves[0];
    const double omega = k_tau * w.cycles / s.repeat_period;
    const double exact = wrapped_phase(w, 1e6 + 0.37, s.repeat_period);
    double naive = omega * double(float(1e6 + 0.37)) + k_tau * w.phase0;
    naive -= k_tau * std::floor(naive / k_tau);
    EXPECT_GT(std::min(std::abs(naive - exact), k_tau - std::abs(naive - exact)), 0.01);
}

TEST(WaterMathTest, BlendTPingPongs) {
    EXPECT_DOUBLE_EQ(blend_t(0.0, 4.0), 0.0);
    EXPECT_DOUBLE_EQ(blend_t(1.0, 4.0), 0.5);
    EXPECT_DOUBLE_EQ(blend_t(2.0, 4.0), 1.0);
    EXPECT_DOUBLE_EQ(blend_t(3.0, 4.0), 0.5);
    EXPECT_DOUBLE_EQ(blend_t(-1.0, 4.0), 0.5); // negative time (a negative dt) stays in range
    EXPECT_NEAR(blend_t(1e9 + 1.0, 4.0), 0.5, 1e-6);
}

TEST(WaterMathTest, BlendGradientIsExact) {
    Blend b;
    b.maps = blend_heightmaps(8, 24.0, 0.004, 1);
    for (float t : {0.0f, 0.3f, 1.0f}) {
        b.t = t;
        for (float x : {-5.2f, 0.3f, 7.7f})
            for (float z : {-2.9f, 4.4f}) {
                const glm::vec2 p(x, z);
                const float h = 1e-2f;
                const glm::vec3 f = b.field(p);
                const float gx = (b.field(p + glm::vec2(h, 0)).x - b.field(p - glm::vec2(h, 0)).x) / (2 * h);
                const float gz = (b.field(p + glm::vec2(0, h)).x - b.field(p - glm::vec2(0, h)).x) / (2 * h);
                EXPECT_NEAR(f.y, gx, 2e-3f);
                EXPECT_NEAR(f.z, gz, 2e-3f);
            }
    }
}

TEST(WaterMathTest, LatticeRandomSpansItsRange) {
    float lo = 1, hi = 0;
    for (int i = 0; i < 4096; ++i) {
        const float r = g::lattice_random(i % 64, i / 64, 7u);
        lo = std::min(lo, r), hi = std::max(hi, r);
    }
    EXPECT_LT(lo, 0.01f);
    EXPECT_GT(hi, 0.99f);
    EXPECT_LE(hi, 1.0f);
    EXPECT_GE(lo, 0.0f);
}

// The seed's blend flattens the waves mid-cycle: the two heightmaps are uncorrelated, so the
// variance of (1 - t) h0 + t h1 is ((1 - t)^2 + t^2) of theirs, half at t = 0.5. Printed for the README.
TEST(WaterMathTest, BlendVarianceOverACycle) {
    Blend b;
    b.maps = blend_heightmaps(8, 24.0, 0.004, 1);
    double v0 = 0;
    std::printf("blend t, height variance (world units^2), ratio to t = 0\n");
    for (float t : {0.0f, 0.125f, 0.25f, 0.375f, 0.5f, 0.625f, 0.75f, 0.875f, 1.0f}) {
        b.t = t;
        double sum = 0, sq = 0;
        const int n = 256;
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const double h = b.field(glm::vec2(float(i) * 0.375f - 48.0f, float(j) * 0.375f - 48.0f)).x;
                sum += h, sq += h * h;
            }
        const double mean = sum / (n * n), var = sq / (n * n) - mean * mean;
        if (t == 0.0f) v0 = var;
        std::printf("%.3f %.6g %.3f\n", double(t), var, var / v0);
        if (t == 0.5f) {
            EXPECT_GT(var / v0, 0.3);
            EXPECT_LT(var / v0, 0.75);
        }
    }
}

// Angular error of the seed's finite differences against the analytic normal at the grid's
// vertices, per resolution of the 192-unit grid of scenes/water.json. Printed for the README.
TEST(WaterMathTest, FiniteDifferenceErrorPerResolution) {
    std::vector<glm::vec4> w;
    pack_gerstner(gerstner_waves(scene_waves()), 1.0, 120.0, w);
    Blend b;
    b.maps = blend_heightmaps(8, 24.0, 0.004, 1);
    std::printf("model resolution spacing mean_deg max_deg\n");
    double previous[2] = {1e9, 1e9};
    for (int res : {64, 128, 256, 512, 1024}) {
        const float d = 192.0f / float(res);
        for (int model = 0; model < 2; ++model) {
            double sum = 0, mx = 0;
            int count = 0;
            // The central 48x48 units at the grid's own vertices (the island's surroundings).
            for (int j = 0; j * d <= 48.0f; ++j)
                for (int i = 0; i * d <= 48.0f; ++i) {
                    const glm::vec2 p(-24.0f + float(i) * d, -24.0f + float(j) * d);
                    const double a = model == 0 ? angle_deg(gerstner_normal_fd(w, p, d), gerstner_normal(w, p))
                                                : angle_deg(b.normal_fd(p, d), g::height_normal(b.field(p)));
                    sum += a, mx = std::max(mx, a), ++count;
                }
            const double mean = sum / count;
            std::printf("%s %d %.4f %.4f %.4f\n", model == 0 ? "gerstner" : "blend", res, double(d), mean, mx);
            // Below 256 cells the grid is coarser than the blend's random amplitudes (1 unit):
            // differences there alias rather than converge.
            if (res >= 256) {
                EXPECT_LT(mean, previous[model]) << "the error should fall with the spacing";
            }
            previous[model] = mean;
        }
    }
}

// The highlight's GGX against its closed forms: light, view and normal aligned give
// F0 / (4 pi alpha^2); nothing on the unlit side or seen from below; energy bounded: the
// highlight integrated over light directions (for one view) stays below 1.
TEST(WaterMathTest, GgxHighlightClosedForms) {
    const glm::vec3 up(0, 1, 0);
    for (float r : {0.1f, 0.3f, 1.0f}) {
        const float alpha = r * r;
        EXPECT_NEAR(g::water_ggx_specular(up, up, up, r, 0.02f), 0.02f / (4.0f * 3.14159265f * alpha * alpha),
                    1e-4f * 0.02f / (alpha * alpha))
            << r;
    }
    EXPECT_EQ(g::water_ggx_specular(up, -up, up, 0.1f, 0.02f), 0.0f);
    EXPECT_EQ(g::water_ggx_specular(up, up, -up, 0.1f, 0.02f), 0.0f);
    EXPECT_TRUE(std::isfinite(g::water_ggx_specular(glm::vec3(0), up, up, 0.0f, 0.02f)));
    // Roughness 0 is clamped to 0.02: a finite, very tall peak.
    EXPECT_TRUE(std::isfinite(g::water_ggx_specular(up, up, up, 0.0f, 0.02f)));
    // (Roughness from 0.3 up: the midpoint grid resolves those lobes.)
    const glm::vec3 v = glm::normalize(glm::vec3(0.5f, 1.0f, 0.0f));
    for (float r : {0.3f, 0.5f, 1.0f}) {
        double total = 0;
        const int n = 400;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                const double ct = (i + 0.5) / n, phi = 2 * 3.14159265358979 * (j + 0.5) / n;
                const double st = std::sqrt(1 - ct * ct);
                const glm::vec3 l(float(st * std::cos(phi)), float(ct), float(st * std::sin(phi)));
                total += g::water_ggx_specular(up, l, v, r, 1.0f) * (2 * 3.14159265358979 / n) / n;
            }
        EXPECT_LE(total, 1.0) << r;
        EXPECT_GT(total, 0.3) << r;
    }
}

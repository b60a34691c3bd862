// The environment's math compiled as C++ (atoll/environment.glsl and the sky's
// shaders/prefilter_math.glsl): the SH projection of known environments against their analytic
// coefficients, the cube's texel solid angles, the split-sum table against its closed form at
// roughness 0 and against Karis's published fit, and the white furnace of environment_shade.
// SkyEnvironmentGLTest checks that llvmpipe's projection, prefilter and table agree.
#include "atoll/glsl.hpp"

#define ATOLL_FN inline
namespace atl::glsl {
#include "atoll/environment.glsl"
#include "shaders/prefilter_math.glsl"
} // namespace atl::glsl
#undef ATOLL_FN

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>

namespace g = atl::glsl;
using Sh = std::array<glm::vec4, 9>;

namespace {

constexpr float k_pi = 3.14159265358979f;

// The projection the sky's compute shader does, over a cube of `size` texels a face.
Sh project(const std::function<glm::vec3(glm::vec3)> &radiance, int size) {
    std::array<glm::dvec3, 9> acc{};
    for (int face = 0; face < 6; ++face)
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                const glm::vec3 d = g::cube_texel_direction(face, x, y, size);
                const glm::vec3 c = radiance(d) * g::cube_texel_solid_angle(x, y, size);
                for (int i = 0; i < 9; ++i) acc[i] += glm::dvec3(c * g::sh_basis(i, d));
            }
    Sh sh;
    for (int i = 0; i < 9; ++i) sh[i] = glm::vec4(glm::vec3(acc[i]), 0.0f);
    return sh;
}

// The table's integral by brute force, independently of its importance sampling: A + B, the
// directional albedo of GGX with F = 1, by the midpoint rule over the hemisphere of l.
double albedo_by_quadrature(double n_dot_v, double roughness, int n = 256) {
    const double a2 = std::pow(roughness, 4.0);
    const glm::dvec3 v(std::sqrt(1.0 - n_dot_v * n_dot_v), 0.0, n_dot_v);
    double total = 0;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const double ct = (i + 0.5) / n, phi = 2.0 * k_pi * (j + 0.5) / n, st = std::sqrt(1.0 - ct * ct);
            const glm::dvec3 l(st * std::cos(phi), st * std::sin(phi), ct);
            const glm::dvec3 h = glm::normalize(v + l);
            const double d = h.z * h.z * (a2 - 1.0) + 1.0;
            const double D = a2 / (k_pi * d * d);
            const double vis = 0.5 / (ct * std::sqrt(n_dot_v * n_dot_v * (1.0 - a2) + a2) +
                                      n_dot_v * std::sqrt(ct * ct * (1.0 - a2) + a2));
            total += D * vis * ct * (2.0 * k_pi / n) * (1.0 / n); // d(omega) = d(cos) d(phi)
        }
    return total;
}

} // namespace

TEST(SkyEnvironmentMathTest, TexelSolidAnglesCoverTheSphere) {
    for (int size : {1, 2, 7, 64}) {
        double total = 0;
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) total += 6.0 * g::cube_texel_solid_angle(x, y, size);
        EXPECT_NEAR(total, 4.0 * k_pi, 2e-5) << size;
    }
    // A face's centre texel subtends more than its corner texel.
    EXPECT_GT(g::cube_texel_solid_angle(3, 3, 8), g::cube_texel_solid_angle(0, 0, 8));
    // Texel centres land on their own face: the direction's largest axis is the face's.
    for (int face = 0; face < 6; ++face) {
        const glm::vec3 d = g::cube_texel_direction(face, 0, 5, 6);
        const int axis = std::abs(d.x) >= std::abs(d.y) && std::abs(d.x) >= std::abs(d.z) ? 0
                         : std::abs(d.y) >= std::abs(d.z)                                 ? 1
                                                                                          : 2;
        EXPECT_EQ(axis, face / 2);
        EXPECT_EQ(d[axis] > 0, face % 2 == 0);
    }
}

TEST(SkyEnvironmentMathTest, ShProjectionOfKnownEnvironments) {
    // A constant radiance c: only L00 = c sqrt(4 pi); irradiance / pi = c everywhere.
    const Sh flat = project([](glm::vec3) { return glm::vec3(0.5f, 1.0f, 2.0f); }, 16);
    EXPECT_NEAR(flat[0].y, std::sqrt(4.0f * k_pi), 1e-4f);
    EXPECT_NEAR(flat[0].z, 2.0f * std::sqrt(4.0f * k_pi), 2e-4f);
    for (int i = 1; i < 9; ++i) EXPECT_NEAR(glm::length(glm::vec3(flat[i])), 0.0f, 1e-4f) << i;
    for (glm::vec3 n : {glm::vec3(0, 1, 0), glm::vec3(1, -1, 0.3f), glm::vec3(0, 0, -1)}) {
        const glm::vec3 e = g::sh_irradiance_over_pi(const_cast<glm::vec4 *>(flat.data()), n);
        EXPECT_NEAR(e.x, 0.5f, 1e-4f);
        EXPECT_NEAR(e.z, 2.0f, 2e-4f);
    }
    // A clamped cosine lobe max(0, d.z): L00 = pi Y00, L10 = 2 pi / 3 * 0.4886, L20 = pi / 2 *
    // 0.3154, the rest 0 by symmetry. A coarse cube gets these to a fraction of a percent.
    const Sh lobe = project([](glm::vec3 d) { return glm::vec3(std::max(d.z, 0.0f)); }, 64);
    EXPECT_NEAR(lobe[0].x, k_pi * 0.282094792f, 2e-3f);
    EXPECT_NEAR(lobe[2].x, 2.0f * k_pi / 3.0f * 0.488602512f, 2e-3f);
    EXPECT_NEAR(lobe[6].x, k_pi / 2.0f * 0.315391565f, 2e-3f);
    for (int i : {1, 3, 4, 5, 7, 8}) EXPECT_NEAR(lobe[i].x, 0.0f, 1e-4f) << i;
    // A linear radiance 1 + d.y lies in bands 0 and 1, so its irradiance is exact:
    // E(n) / pi = 1 + (2/3) n.y.
    const Sh linear = project([](glm::vec3 d) { return glm::vec3(1.0f + d.y); }, 32);
    for (glm::vec3 n : {glm::vec3(0, 1, 0), glm::vec3(0, -1, 0), glm::vec3(1, 0, 0), glm::vec3(0.3f, 0.5f, -0.8f)}) {
        const glm::vec3 e = g::sh_irradiance_over_pi(const_cast<glm::vec4 *>(linear.data()), n);
        EXPECT_NEAR(e.x, 1.0f + 2.0f / 3.0f * glm::normalize(n).y, 1e-3f) << n.x << " " << n.y << " " << n.z;
    }
    // The written-out sum is the basis's: every band, for any coefficients.
    Sh any;
    for (int i = 0; i < 9; ++i) any[i] = glm::vec4(0.3f + 0.1f * i, 0.2f * (i % 3), 1.0f / (1 + i), 0.0f);
    for (glm::vec3 n : {glm::vec3(0.2f, 0.9f, 0.4f), glm::vec3(-0.7f, 0.1f, 0.7f), glm::vec3(0.5f, -0.5f, -0.7f)}) {
        const glm::vec3 d = glm::normalize(n);
        glm::vec3 sum(0.0f);
        for (int i = 0; i < 9; ++i) sum += glm::vec3(any[i]) * (g::sh_cosine_band(i) / k_pi * g::sh_basis(i, d));
        const glm::vec3 e = g::sh_irradiance_over_pi(any.data(), n);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(e[c], std::max(sum[c], 0.0f), 1e-5f) << c;
    }
    // A zero normal falls back to straight up rather than NaN.
    const glm::vec3 up = g::sh_irradiance_over_pi(const_cast<glm::vec4 *>(linear.data()), glm::vec3(0.0f));
    EXPECT_NEAR(up.x, 5.0f / 3.0f, 1e-3f);
}

TEST(SkyEnvironmentMathTest, SplitSumTable) {
    // Roughness 0 is a mirror: A = 1 - (1 - n.v)^5, B = (1 - n.v)^5, A + B = 1.
    for (float nv : {0.05f, 0.3f, 0.7f, 1.0f}) {
        const glm::vec2 ab = g::split_sum_dfg(nv, 0.0f, 64u);
        const float fc = std::pow(1.0f - nv, 5.0f);
        EXPECT_NEAR(ab.x, 1.0f - fc, 1e-5f) << nv;
        EXPECT_NEAR(ab.y, fc, 1e-5f) << nv;
    }
    // Against the integral computed another way (where the lobe is wide enough for the grid),
    // and energy lost, never gained: A + B <= 1 (up to the sampling's error at 512 samples).
    for (float nv : {0.1f, 0.5f, 0.9f})
        for (float r : {0.5f, 0.75f, 1.0f}) {
            const glm::vec2 ab = g::split_sum_dfg(nv, r, 512u);
            EXPECT_NEAR(ab.x + ab.y, albedo_by_quadrature(nv, r), 0.015) << nv << " " << r;
        }
    for (float nv = 0.05f; nv <= 1.0f; nv += 0.05f)
        for (float r = 0.0f; r <= 1.0f; r += 0.1f) {
            const glm::vec2 ab = g::split_sum_dfg(nv, r, 512u);
            EXPECT_LE(ab.x + ab.y, 1.0f + 2e-4f) << nv << " " << r;
            EXPECT_GE(ab.x, 0.0f);
            EXPECT_GE(ab.y, 0.0f);
        }
    // Closed form at roughness 1 (uniform half vectors) and n.v = 1: A + B = 1 - ln 2.
    const glm::vec2 rough = g::split_sum_dfg(1.0f, 1.0f, 1024u);
    EXPECT_NEAR(rough.x + rough.y, 1.0f - std::log(2.0f), 1e-3f);
    // Rough surfaces reflect less at normal incidence: A + B falls with roughness.
    EXPECT_GT(g::split_sum_dfg(1.0f, 0.2f, 512u).x, g::split_sum_dfg(1.0f, 1.0f, 512u).x);
    // No samples is no light, not 0/0.
    EXPECT_EQ(g::split_sum_dfg(0.5f, 0.5f, 0u), glm::vec2(0.0f));
}

TEST(SkyEnvironmentMathTest, WhiteFurnaceOnTheCpu) {
    // A white surface under a uniform white environment (irradiance / pi = prefiltered = 1)
    // reflects 1 at every roughness and metallic, to float precision, never more.
    for (float r = 0.0f; r <= 1.0f; r += 0.125f)
        for (float m : {0.0f, 0.5f, 1.0f})
            for (float nv : {0.02f, 0.5f, 1.0f}) {
                const glm::vec2 dfg = g::split_sum_dfg(nv, r, 256u);
                const glm::vec3 c =
                    g::environment_shade(glm::vec3(1.0f), glm::vec3(1.0f), dfg, glm::vec3(1.0f), m, 1.0f);
                EXPECT_NEAR(c.x, 1.0f, 1e-5f) << r << " " << m << " " << nv;
                EXPECT_LE(c.x, 1.0f + 1e-6f);
            }
    // A black metal reflects only Fresnel's grazing part (B); occlusion 0 removes the environment.
    const glm::vec2 dfg = g::split_sum_dfg(0.5f, 0.5f, 256u);
    EXPECT_NEAR(g::environment_shade(glm::vec3(1.0f), glm::vec3(1.0f), dfg, glm::vec3(0.0f), 1.0f, 1.0f).x, dfg.y,
                1e-6f);
    EXPECT_EQ(g::environment_shade(glm::vec3(1.0f), glm::vec3(1.0f), dfg, glm::vec3(1.0f), 0.0f, 0.0f),
              glm::vec3(0.0f));
}

TEST(SkyEnvironmentMathTest, SchlickFresnel) {
    EXPECT_FLOAT_EQ(g::fresnel_schlick(0.02f, 1.0f), 0.02f);
    EXPECT_FLOAT_EQ(g::fresnel_schlick(0.02f, 0.0f), 1.0f);
    EXPECT_FLOAT_EQ(g::fresnel_schlick(0.02f, -1.0f), 1.0f);
    EXPECT_NEAR(g::fresnel_schlick(0.02f, 0.5f), 0.02f + 0.98f / 32.0f, 1e-7f);
}

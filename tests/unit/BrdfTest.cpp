// The physically based BRDF of the installed SDK (shaders/atoll/brdf.glsl through
// atoll/brdf.hpp: the code the GPU runs) against its closed forms: Schlick's Fresnel at normal
// and grazing incidence, GGX and the height-correlated Smith visibility at alpha 0 and 1, GGX's
// normalisation, Lambert's 1 / pi, and the energy a surface reflects under uniform light.
#include "atoll/brdf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace b = atl::brdf;
namespace g = atl::glsl;

namespace {

constexpr float kPi = 3.14159265358979f;

// Directional albedo: the integral over the hemisphere of light directions l of f(v, l) n.l
// (what brdf_evaluate returns) for the view at `theta_v` from the normal (0, 0, 1), by the
// midpoint rule in (cos theta, phi), where d(omega) = d(cos theta) d(phi).
glm::vec3 albedo(const b::Material &m, float theta_v, int steps = 256) {
    const glm::vec3 n(0, 0, 1), v(std::sin(theta_v), 0, std::cos(theta_v));
    glm::vec3 sum(0.0f);
    for (int i = 0; i < steps; ++i) {
        const float mu = (float(i) + 0.5f) / float(steps); // cos theta_l
        const float s = std::sqrt(1.0f - mu * mu);
        for (int j = 0; j < 2 * steps; ++j) {
            const float phi = (float(j) + 0.5f) / float(2 * steps) * 2.0f * kPi;
            const glm::vec3 l(s * std::cos(phi), s * std::sin(phi), mu);
            sum += b::brdf_evaluate(n, l, v, m);
        }
    }
    return sum * (1.0f / float(steps)) * (2.0f * kPi / float(2 * steps));
}

} // namespace

TEST(BrdfTest, SchlickFresnelIsF0AtNormalIncidenceAndOneAtGrazing) {
    const glm::vec3 f0(0.04f, 0.5f, 0.95f);
    const glm::vec3 normal = b::brdf_fresnel_schlick(f0, 1.0f, 1.0f);
    const glm::vec3 grazing = b::brdf_fresnel_schlick(f0, 1.0f, 0.0f);
    for (int c = 0; c < 3; ++c) {
        EXPECT_FLOAT_EQ(normal[c], f0[c]);
        EXPECT_FLOAT_EQ(grazing[c], 1.0f);
    }
    // (1 - u)^5 in between: u = 0.5 gives f0 + (1 - f0) / 32; monotonic towards grazing.
    EXPECT_NEAR(b::brdf_fresnel_schlick(f0, 1.0f, 0.5f).x, 0.04f + 0.96f / 32.0f, 1e-6f);
    float last = 0.0f;
    for (float u = 1.0f; u >= 0.0f; u -= 0.125f) {
        const float f = b::brdf_fresnel_schlick(f0, 1.0f, u).x;
        EXPECT_GE(f, last) << u;
        last = f;
    }
}

TEST(BrdfTest, GgxDistributionAtRoughnessZeroAndOne) {
    // alpha = 1: 1 / pi for every half vector.
    for (float noh : {0.0f, 0.3f, 0.7f, 1.0f}) EXPECT_NEAR(b::brdf_distribution_ggx(noh, 1.0f), 1.0f / kPi, 1e-6f);
    // alpha = 0: a delta at the normal, so 0 everywhere else.
    for (float noh : {0.0f, 0.5f, 0.999f}) EXPECT_EQ(b::brdf_distribution_ggx(noh, 0.0f), 0.0f) << noh;
    // The peak is 1 / (pi alpha^2).
    EXPECT_NEAR(b::brdf_distribution_ggx(1.0f, 0.25f), 1.0f / (kPi * 0.0625f), 1e-4f);
    // Normalised: the projected microfacet area integrates to 1 (D(h) n.h over the hemisphere).
    for (float a : {0.2f, 0.5f, 1.0f}) {
        double sum = 0.0;
        const int steps = 20000;
        for (int i = 0; i < steps; ++i) {
            const float mu = (float(i) + 0.5f) / float(steps);
            sum += double(b::brdf_distribution_ggx(mu, a)) * mu * (2.0 * kPi / steps);
        }
        EXPECT_NEAR(sum, 1.0, 2e-3) << "alpha " << a;
    }
}

TEST(BrdfTest, SmithVisibilityAtRoughnessZeroAndOne) {
    for (float nov : {0.1f, 0.5f, 1.0f})
        for (float nol : {0.2f, 0.6f, 1.0f}) {
            // alpha = 0: no masking or shadowing, V = 1 / (4 n.l n.v).
            EXPECT_NEAR(b::brdf_visibility_smith_ggx(nov, nol, 0.0f), 1.0f / (4.0f * nol * nov), 1e-5f);
            // alpha = 1: 0.5 / (n.l + n.v).
            EXPECT_NEAR(b::brdf_visibility_smith_ggx(nov, nol, 1.0f), 0.5f / (nol + nov), 1e-6f);
            // Rougher surfaces shadow more.
            EXPECT_LE(b::brdf_visibility_smith_ggx(nov, nol, 0.7f), b::brdf_visibility_smith_ggx(nov, nol, 0.3f));
        }
    EXPECT_EQ(b::brdf_visibility_smith_ggx(0.0f, 0.0f, 0.0f), 0.0f) << "0/0 is defined";
}

TEST(BrdfTest, LambertAndTheMetallicParameterisation) {
    EXPECT_FLOAT_EQ(b::brdf_diffuse_lambert(), 1.0f / kPi);
    b::Material m = b::atoll_material(glm::vec3(0.8f, 0.4f, 0.2f), 0.0f, 0.5f);
    EXPECT_EQ(b::brdf_diffuse_color(m), m.base_color);
    EXPECT_NEAR(b::brdf_f0(m).x, 0.04f, 1e-7f) << "glTF's dielectric F0";
    m.metallic = 1.0f;
    EXPECT_EQ(b::brdf_diffuse_color(m), glm::vec3(0.0f));
    EXPECT_EQ(b::brdf_f0(m), m.base_color) << "a metal reflects its base colour";
}

// Energy: a white Lambert surface (no specular) reflects all of the light (1 within the
// integration's error) from every view; a white metal (F0 = 1) at most all of it, losing more
// to single-scattering GGX as it gets rougher, down to the closed form at alpha = 1 (D = 1 / pi,
// V = 0.5 / (n.l + n.v), so E = 1 - n.v ln((1 + n.v) / n.v)); a dielectric of albedo 0.8 less
// than all of it.
TEST(BrdfTest, ReflectedEnergyIsBounded) {
    b::Material diffuse = b::atoll_material(glm::vec3(1.0f), 0.0f, 1.0f);
    diffuse.reflectance = 0.0f;
    for (float theta : {0.0f, 0.6f, 1.2f}) EXPECT_NEAR(albedo(diffuse, theta).x, 1.0f, 0.01f) << theta;
    const float nov = std::cos(0.5f);
    const float closed = 1.0f - nov * std::log((1.0f + nov) / nov);
    float last = 2.0f;
    for (float r : {0.1f, 0.3f, 0.6f, 1.0f}) {
        const b::Material metal = b::atoll_material(glm::vec3(1.0f), 1.0f, r);
        const float e = albedo(metal, 0.5f).x;
        EXPECT_LE(e, 1.0f + 0.01f) << "roughness " << r;
        EXPECT_GE(e, closed - 0.005f) << "roughness " << r;
        EXPECT_LE(e, last + 1e-3f) << "rougher loses more";
        last = e;
    }
    EXPECT_NEAR(last, closed, 0.005f) << "alpha = 1";
    for (float r : {0.2f, 0.5f, 1.0f})
        EXPECT_LT(albedo(b::atoll_material(glm::vec3(0.8f), 0.0f, r), 0.5f).x, 1.0f) << r;
}

// Degenerate inputs stay finite; no light arrives from below the surface; a white rough
// dielectric facing a light reflects what Blinn-Phong's Lambert term gives (the units
// brdf.glsl documents), plus its small specular.
TEST(BrdfTest, LightContributionMatchesTheBlinnPhongUnits) {
    const b::Material m = b::atoll_material(glm::vec3(1.0f), 0.0f, 1.0f);
    const glm::vec3 n(0, 1, 0);
    EXPECT_EQ(b::brdf_evaluate(n, glm::vec3(0, -1, 0), glm::vec3(0, 1, 0), m), glm::vec3(0.0f));
    const glm::vec3 zero = b::brdf_evaluate(glm::vec3(0.0f), glm::vec3(0.0f), glm::vec3(0.0f), m);
    EXPECT_TRUE(std::isfinite(zero.x) && std::isfinite(zero.y) && std::isfinite(zero.z));
    const b::Material mirror = b::atoll_material(glm::vec3(1.0f), 1.0f, 0.0f);
    const glm::vec3 peak = b::brdf_evaluate(n, n, n, mirror);
    EXPECT_TRUE(std::isfinite(peak.x) && peak.x > 1.0f) << "roughness clamped: a finite, bright peak";

    g::AtollLight sun{};
    sun.position_type = glm::vec4(0, 0, 0, g::ATOLL_LIGHT_DIRECTIONAL);
    sun.direction_range = glm::vec4(0, -1, 0, 0);
    sun.color_intensity = glm::vec4(1, 1, 1, 2);
    sun.attenuation = glm::vec4(1, 0, 0, 0);
    const glm::vec3 world(0.0f), to_view(0, 1, 0);
    const glm::vec3 lambert = g::light_contribution(sun, world, n, to_view, glm::vec3(1.0f), 1.0f);
    const glm::vec3 brdf = b::brdf_light_contribution(sun, world, n, to_view, m, 1.0f);
    EXPECT_NEAR(lambert.x, 2.0f, 1e-6f);
    EXPECT_GE(brdf.x, lambert.x);
    EXPECT_LE(brdf.x, lambert.x * 1.1f);
    EXPECT_EQ(b::brdf_light_contribution(sun, world, n, to_view, m, 0.0f), glm::vec3(0.0f)) << "in shadow";
}

// The ambient fit (Karis' analytic split-sum) reflects nearly all of a white mirror's light at
// normal view and F0-weighted light for a dielectric; occlusion scales it.
TEST(BrdfTest, AmbientReflection) {
    const glm::vec3 n(0, 1, 0);
    EXPECT_NEAR(b::brdf_ambient_specular(glm::vec3(1.0f), 1.0f, 0.0f).x, 1.0f, 0.05f);
    EXPECT_LT(b::brdf_ambient_specular(glm::vec3(0.04f), 1.0f, 0.5f).x, 0.06f);
    b::Material m = b::atoll_material(glm::vec3(0.5f), 0.0f, 0.8f);
    const glm::vec3 open = b::brdf_ambient(n, n, m, glm::vec3(1.0f));
    m.occlusion = 0.25f;
    EXPECT_NEAR(b::brdf_ambient(n, n, m, glm::vec3(1.0f)).x, 0.25f * open.x, 1e-6f);
    EXPECT_GT(open.x, 0.5f);
    EXPECT_LT(open.x, 0.6f);
}

// The shared height-field GLSL, compiled as C++, against an analytic height field; the decoder
// of heightmap encodings; and the numerical hazards of DESIGN.md. Prints the normal-error
// table the README quotes.
#include "heightmap.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace atl::terrain;

namespace {

constexpr double k_pi = 3.14159265358979323846;
// v(u, w) in [0.2, 0.8] over the unit square; heights are v * scale over world x world.
double field(double u, double w) {
    return 0.5 + 0.3 * std::sin(2 * k_pi * (0.8 * u + 0.1)) * std::cos(2 * k_pi * 0.6 * w);
}
glm::dvec2 field_gradient(double u, double w) {
    return {0.3 * 2 * k_pi * 0.8 * std::cos(2 * k_pi * (0.8 * u + 0.1)) * std::cos(2 * k_pi * 0.6 * w),
            -0.3 * 2 * k_pi * 0.6 * std::sin(2 * k_pi * (0.8 * u + 0.1)) * std::sin(2 * k_pi * 0.6 * w)};
}

// bits: 8 or 16 quantise like a PNG; 0 keeps floats.
Heights sample(uint32_t n, int bits) {
    std::vector<float> px(size_t(n) * n);
    for (uint32_t z = 0; z < n; ++z)
        for (uint32_t x = 0; x < n; ++x) {
            double v = field(double(x) / (n - 1), double(z) / (n - 1));
            if (bits) v = std::round(v * ((1 << bits) - 1)) / ((1 << bits) - 1);
            px[size_t(z) * n + x] = float(v);
        }
    return decode(px.data(), n, n, 1, false, Encoding::greyscale, 0, -32768, "analytic");
}

struct Error {
    double interior_mean = 0, interior_max = 0, border_mean = 0, border_max = 0;
};

Error normal_error(const Heights &h, float world, float scale, NormalMethod m) {
    Error e;
    size_t ni = 0, nb = 0;
    const int n = int(h.width);
    for (int z = 0; z < n; ++z)
        for (int x = 0; x < n; ++x) {
            const glm::dvec2 g =
                field_gradient(double(x) / (n - 1), double(z) / (n - 1)) * double(scale) / double(world);
            const glm::dvec3 exact = glm::normalize(glm::dvec3(-g.x, 1.0, -g.y));
            const glm::dvec3 got = glm::dvec3(normal_at(h, x, z, world, scale, m));
            const double deg = std::acos(std::clamp(glm::dot(exact, got), -1.0, 1.0)) * 180.0 / k_pi;
            const bool border = x == 0 || z == 0 || x == n - 1 || z == n - 1;
            (border ? e.border_mean : e.interior_mean) += deg;
            double &mx = border ? e.border_max : e.interior_max;
            mx = std::max(mx, deg);
            ++(border ? nb : ni);
        }
    e.interior_mean /= double(ni);
    e.border_mean /= double(nb);
    return e;
}

} // namespace

TEST(HeightfieldTest, CentralDifferencesMatchTheAnalyticFieldInsideAndAtBorders) {
    const auto h = sample(257, 0);
    const auto e = normal_error(h, 64.0f, 16.0f, NormalMethod::central);
    EXPECT_LT(e.interior_max, 0.05);
    EXPECT_LT(e.border_max, 0.2); // one-sided second order: same order of error at the edge
    const auto clamped = normal_error(h, 64.0f, 16.0f, NormalMethod::central_clamp);
    EXPECT_GT(clamped.border_max, 10 * e.border_max); // clamp-to-edge halves the border slope
}

TEST(HeightfieldTest, SlopeFormulasAreExactForQuadratics) {
    auto f = [](float x) { return 3.0f * x * x - 2.0f * x + 1.0f; }; // f' = 6x - 2
    const float h = 0.5f;
    using atl::glsl::heightfield_slope;
    EXPECT_NEAR(heightfield_slope(0, 0, f(0), f(h), f(2 * h), 0, 5, h, 1), -2.0f, 1e-5f);
    EXPECT_NEAR(heightfield_slope(f(0), f(h), f(2 * h), 0, 0, 4, 5, h, 1), 6.0f * 2 * h - 2.0f, 1e-5f);
    EXPECT_NEAR(heightfield_slope(f(0), f(h), f(2 * h), f(3 * h), f(4 * h), 2, 5, h, 1), 6.0f * 2 * h - 2.0f, 1e-5f);
}

// The README's CPU table, and the order it shows: 8-bit terracing dominates (16 bits are ten
// times better inside, for every method), a steeper field is harder, and with 16-bit data the
// one-sided second-order border (central) is ten times better than clamping or the seed's.
TEST(HeightfieldTest, NormalErrorTableOrder) {
    std::printf("method,bits,height_scale,interior_mean_deg,interior_max_deg,border_mean_deg,border_max_deg\n");
    const char *names[] = {"seed", "central", "central_clamp"};
    const int bit_depths[] = {8, 16};
    const float scales[] = {16.0f, 256.0f};
    Error e[3][2][2];
    for (int m = 0; m < 3; ++m)
        for (int b = 0; b < 2; ++b)
            for (int s = 0; s < 2; ++s) {
                const auto &r = e[m][b][s] =
                    normal_error(sample(513, bit_depths[b]), 64.0f, scales[s], NormalMethod(m));
                std::printf("%s,%d,%g,%.4f,%.4f,%.4f,%.4f\n", names[m], bit_depths[b], scales[s], r.interior_mean,
                            r.interior_max, r.border_mean, r.border_max);
                EXPECT_TRUE(std::isfinite(r.interior_max) && std::isfinite(r.border_max));
            }
    for (int m = 0; m < 3; ++m)
        for (int s = 0; s < 2; ++s) {
            EXPECT_LT(e[m][1][s].interior_mean, 0.1 * e[m][0][s].interior_mean)
                << names[m] << " at scale " << scales[s];
            for (int b = 0; b < 2; ++b)
                EXPECT_GT(e[m][b][1].interior_mean, e[m][b][0].interior_mean)
                    << names[m] << ", " << bit_depths[b] << " bits";
        }
    for (int s = 0; s < 2; ++s)
        for (int other : {0, 2})
            EXPECT_LT(e[1][1][s].border_mean, 0.1 * e[other][1][s].border_mean)
                << "central against " << names[other] << " at scale " << scales[s];
}

TEST(HeightfieldTest, NumericalHazardsGiveFiniteUnitNormals) {
    const auto h = sample(17, 16);
    for (float scale : {0.0f, 1e-6f, 1e6f})
        for (float world : {0.0f, 1e-6f, 64.0f, 1e6f})
            for (int m = 0; m < 3; ++m)
                for (int z : {0, 8, 16})
                    for (int x : {0, 1, 16}) {
                        const glm::vec3 n = normal_at(h, x, z, world, scale, NormalMethod(m));
                        ASSERT_TRUE(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z));
                        ASSERT_NEAR(glm::length(n), 1.0f, 1e-4f) << scale << " " << world << " " << m;
                        ASSERT_GE(n.y, 0.0f);
                    }
    // 1x1, 2x2 and 4097x17 heightmaps.
    for (auto [w, hgt] : {std::pair{1u, 1u}, {2u, 2u}, {4097u, 17u}}) {
        std::vector<float> px(size_t(w) * hgt, 0.25f);
        px[0] = 0.75f;
        const auto d = decode(px.data(), w, hgt, 1, false, Encoding::greyscale, 0, -32768, "t");
        for (int m = 0; m < 3; ++m) {
            const glm::vec3 n = normal_at(d, 0, 0, 64.0f, 16.0f, NormalMethod(m));
            ASSERT_TRUE(std::isfinite(n.x + n.y + n.z) && std::abs(glm::length(n) - 1.0f) < 1e-4f) << w << "x" << hgt;
        }
    }
    // Zero normal and zero light direction in the shading.
    const glm::vec3 c =
        atl::glsl::terrain_shade(glm::vec3(0.5f), glm::vec3(0.0f), glm::vec3(0.0f), glm::vec3(1.0f), glm::vec3(0.1f));
    EXPECT_TRUE(std::isfinite(c.x + c.y + c.z));
    const glm::vec3 a = atl::glsl::terrain_albedo(0.5f, 0.0f, 0.5f, 0.0f);
    EXPECT_TRUE(std::isfinite(a.x + a.y + a.z));
}

TEST(HeightfieldTest, DecodesTerrainRgbAndFillsVoids) {
    // (R, G, B) = (1, 134, 160): (65536 + 34304 + 160) * 0.1 - 10000 = 0 m; (1, 138, 56) = +92 m.
    const float px[] = {1 / 255.f, 134 / 255.f, 160 / 255.f, 1 / 255.f, 138 / 255.f, 56 / 255.f};
    const auto h = decode(px, 2, 1, 3, false, Encoding::terrain_rgb, 0, -32768, "rgb");
    EXPECT_NEAR(h.low, 0.0, 1e-6);
    EXPECT_NEAR(h.high, 92.0, 1e-6);
    EXPECT_EQ(h.values[0], 0.0f);
    EXPECT_EQ(h.values[1], 1.0f);
    const float metres[] = {12.0f, NAN, -32768.0f, 40.0f, INFINITY, 20.0f};
    const auto v = decode(metres, 3, 2, 1, true, Encoding::greyscale, 0, -32768, "dem");
    EXPECT_EQ(v.voids, 3u);
    EXPECT_EQ(v.low, 12.0);
    for (float x : v.values) EXPECT_TRUE(x >= 0.0f && x <= 1.0f);
    const float all_void[] = {NAN, -32768.0f};
    EXPECT_THROW(decode(all_void, 2, 1, 1, true, Encoding::greyscale, 0, -32768, "void"), std::runtime_error);
    EXPECT_THROW(decode(px, 2, 1, 3, false, Encoding::greyscale, 5, -32768, "chan"), std::runtime_error);
    const float flat[] = {5.0f, 5.0f};
    for (float x : decode(flat, 2, 1, 1, true, Encoding::greyscale, 0, -32768, "flat").values) EXPECT_EQ(x, 0.0f);
}

TEST(HeightfieldTest, SharedAnalyticFieldAndNormalMatchTheDoublePrecisionOnes) {
    for (double u : {0.0, 0.13, 0.5, 0.77, 1.0})
        for (double w : {0.0, 0.31, 0.9, 1.0}) {
            const glm::vec2 uv{float(u), float(w)};
            EXPECT_NEAR(atl::glsl::heightfield_analytic(uv), field(u, w), 1e-6);
            for (float scale : {16.0f, 256.0f}) {
                const glm::dvec2 g = field_gradient(u, w) * double(scale) / 64.0;
                const glm::dvec3 exact = glm::normalize(glm::dvec3(-g.x, 1.0, -g.y));
                const glm::vec3 got = atl::glsl::heightfield_analytic_normal(uv, 64.0f, scale);
                const glm::dvec3 g3(got); // atan2 of |cross| and dot: acos(dot) cannot resolve 1e-3 degrees
                const double deg = std::atan2(glm::length(glm::cross(exact, g3)), glm::dot(exact, g3)) * 180 / k_pi;
                EXPECT_LT(deg, 1e-3) << u << " " << w;
            }
        }
    // A terrain of zero size: straight up, not 0/0.
    EXPECT_EQ(atl::glsl::heightfield_analytic_normal(glm::vec2(0.3f), 0.0f, 16.0f), glm::vec3(0, 1, 0));
}

TEST(HeightfieldTest, RuleIndexPicksTheBorderRuleWithinATexelOfAnEdge) {
    using atl::glsl::heightfield_rule_index;
    EXPECT_EQ(heightfield_rule_index(0.0f, 9), 0);
    EXPECT_EQ(heightfield_rule_index(0.99f, 9), 0);
    EXPECT_EQ(heightfield_rule_index(1.0f, 9), 1);
    EXPECT_EQ(heightfield_rule_index(7.0f, 9), 1);
    EXPECT_EQ(heightfield_rule_index(7.01f, 9), 8);
    EXPECT_EQ(heightfield_rule_index(8.0f, 9), 8);
    // Two texels: every position is within a texel of an edge.
    EXPECT_EQ(heightfield_rule_index(0.5f, 2), 0);
    EXPECT_EQ(heightfield_rule_index(1.0f, 2), 1); // n - 1 == 1: the last texel's rule
}

namespace {
// The heights a patch shows, straight from the texels: the surface's bilinear pairs and the
// normals' stencil (two texels) beyond each side, as patch_range promises to bound.
PatchRange texel_range(const Heights &h, int patches, int px, int pz) {
    auto span = [&](int p, uint32_t n) {
        const double s0 = double(p) * (n - 1) / patches, s1 = double(p + 1) * (n - 1) / patches;
        return std::pair<int, int>(std::max(int(std::floor(s0)) - 2, 0), std::min(int(std::ceil(s1)) + 2, int(n) - 1));
    };
    const auto [x0, x1] = span(px, h.width);
    const auto [z0, z1] = span(pz, h.height);
    PatchRange r{INFINITY, -INFINITY};
    for (int z = z0; z <= z1; ++z)
        for (int x = x0; x <= x1; ++x) r.lo = std::min(r.lo, h.at(x, z)), r.hi = std::max(r.hi, h.at(x, z));
    return r;
}
} // namespace

TEST(HeightfieldTest, PatchRangesBoundTheirTexelsAndFindFlatPatches) {
    // A flat map with one raised texel: the patches whose texels or normals reach it are not flat.
    Heights h;
    h.width = 65, h.height = 49; // not square, not a multiple of the tiles or the patches
    h.values.assign(size_t(h.width) * h.height, 0.25f);
    const int bx = 30, bz = 20;
    h.values[size_t(bz) * h.width + bx] = 0.75f;
    for (uint32_t block : {1u, 8u}) {
        const auto tiles = tile_bounds(h, block);
        for (int patches : {1, 4, 7, 16}) {
            int flat = 0;
            for (int pz = 0; pz < patches; ++pz)
                for (int px = 0; px < patches; ++px) {
                    const auto exact = texel_range(h, patches, px, pz);
                    const auto r = patch_range(tiles, patches, px, pz);
                    EXPECT_LE(r.lo, exact.lo) << patches << " " << px << "," << pz;
                    EXPECT_GE(r.hi, exact.hi) << patches << " " << px << "," << pz;
                    if (block == 1) { // texel tiles: exactly the texels' range
                        EXPECT_EQ(r.lo, exact.lo);
                        EXPECT_EQ(r.hi, exact.hi);
                    }
                    flat += r.lo == r.hi;
                    EXPECT_EQ(r.lo == r.hi, r.hi == 0.25f) << patches << " " << px << "," << pz;
                }
            // The texel's reach (two beyond a patch) lies in at most 2 x 2 patches, 3 x 3 where
            // patches are narrower than it; whole tiles widen it.
            if (block == 1) {
                EXPECT_GE(flat, patches * patches - (patches >= 16 ? 9 : 4)) << patches << " patches";
            }
            EXPECT_LT(flat, patches * patches) << patches << " patches, tiles of " << block;
        }
    }
    // The bump two texels beyond a patch's edge still unflattens it (the normals' stencil); at
    // three it does not. 64 texels over 8 patches: patch 1 spans texels 8..16 in x.
    Heights g;
    g.width = g.height = 65;
    for (int gap : {2, 3}) {
        g.values.assign(size_t(65) * 65, 0.0f);
        g.values[size_t(12) * 65 + 16 + gap] = 1.0f;
        const auto r = patch_range(tile_bounds(g, 1), 8, 1, 1);
        EXPECT_EQ(r.lo == r.hi, gap == 3) << "gap " << gap;
    }
}

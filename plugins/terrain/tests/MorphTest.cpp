// The tessellated variant's geomorphing (shaders/morph.glsl, compiled as C++): along one edge of
// a patch, the profile the morphed vertices draw of a height field stays continuous while the
// factor sweeps through every level band, and jumps at each band's end without the morph.
#include "atoll/glsl.hpp"

#define ATOLL_FN inline
namespace atl::glsl {
#include "shaders/morph.glsl"
} // namespace atl::glsl
#undef ATOLL_FN

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

using namespace atl::glsl;

namespace {

// A height profile along the edge with detail at every level up to 64 segments.
double height(double x) { return std::sin(7.0 * x) + 0.3 * std::sin(53.0 * x) + 0.1 * std::cos(131.0 * x); }

struct Vertex {
    double x, h;
};

// The edge's vertices as the evaluation stage places them for `factor`: level parts, each
// vertex morphed, its height sampled where it lands.
std::vector<Vertex> edge(float factor, float region) {
    const float level = terrain_morph_level(factor, 64.0f);
    const float morph = terrain_morph_factor(factor, region, 64.0f);
    std::vector<Vertex> v;
    for (int i = 0; i <= int(level); ++i) {
        const double x = terrain_morph_coord(float(i) / level, level, morph);
        v.push_back({x, height(x)});
    }
    return v;
}

// The drawn profile at x: linear between the vertices around it (zero-length segments, where a
// vertex has reached its neighbour, draw nothing).
double profile(const std::vector<Vertex> &v, double x) {
    for (size_t i = 0; i + 1 < v.size(); ++i)
        if (x <= v[i + 1].x && v[i + 1].x > v[i].x)
            return v[i].h + (v[i + 1].h - v[i].h) * (x - v[i].x) / (v[i + 1].x - v[i].x);
    return v.back().h;
}

// The largest change of the profile between consecutive factors as the factor falls from 64 to
// 1 by `step` a frame (a camera receding at constant speed), over 1024 points of the edge.
double largest_jump(float region, float step) {
    double jump = 0;
    std::vector<Vertex> previous = edge(64.0f, region);
    for (float f = 64.0f; f > 1.0f; f *= 1.0f - step) {
        const auto now = edge(f, region);
        for (int s = 0; s <= 1024; ++s) {
            const double x = s / 1024.0;
            jump = std::max(jump, std::abs(profile(now, x) - profile(previous, x)));
        }
        previous = now;
    }
    return jump;
}

} // namespace

// Factors in units of sqrt 2: level L draws the factors (L / sqrt 2, L sqrt 2].
const float k_s = std::sqrt(2.0f);

TEST(MorphTest, LevelsArePowersOfTwoNearestTheFactor) {
    EXPECT_EQ(terrain_morph_level(1.0f, 64.0f), 1.0f);
    EXPECT_EQ(terrain_morph_level(1.4f, 64.0f), 1.0f);
    EXPECT_EQ(terrain_morph_level(1.5f, 64.0f), 2.0f);
    EXPECT_EQ(terrain_morph_level(5.0f, 64.0f), 4.0f);
    EXPECT_EQ(terrain_morph_level(6.0f, 64.0f), 8.0f);
    EXPECT_EQ(terrain_morph_level(16.0f, 64.0f), 16.0f);
    EXPECT_EQ(terrain_morph_level(64.0f, 64.0f), 64.0f);
    // Never above the policy's maximum level (rounded down to a power of two): no morph there.
    EXPECT_EQ(terrain_morph_level(60.0f, 16.0f), 16.0f);
    EXPECT_EQ(terrain_morph_level(60.0f, 12.0f), 8.0f);
    EXPECT_EQ(terrain_morph_factor(13.0f, 0.3f, 12.0f), 0.0f);
    for (float bad : {0.0f, -3.0f, std::numeric_limits<float>::quiet_NaN()}) {
        EXPECT_EQ(terrain_morph_level(bad, 64.0f), 1.0f) << bad;
        EXPECT_EQ(terrain_morph_factor(bad, 0.3f, 64.0f), 0.0f) << bad;
    }
}

TEST(MorphTest, MorphRisesOverTheLastPartOfEachBand) {
    // Level 8 draws the factors (4 sqrt 2, 8 sqrt 2]; q = 8 / (f / sqrt 2) - 1 is 1/3 at
    // f = 6 sqrt 2: outside a region of 0.3.
    EXPECT_EQ(terrain_morph_factor(8.0f * k_s, 0.3f, 64.0f), 0.0f);
    EXPECT_EQ(terrain_morph_factor(6.0f * k_s, 0.3f, 64.0f), 0.0f);
    EXPECT_NEAR(terrain_morph_factor(4.0001f * k_s, 0.3f, 64.0f), 1.0f, 1e-3f);
    EXPECT_NEAR(terrain_morph_factor(8.0f / 1.85f * k_s, 0.3f, 64.0f), 0.5f, 1e-4f) << "q = 0.85, half way through";
    EXPECT_EQ(terrain_morph_factor(1.2f, 0.3f, 64.0f), 0.0f) << "level 1 has nothing coarser";
    EXPECT_EQ(terrain_morph_factor(4.0001f * k_s, 0.0f, 64.0f), 0.0f) << "region 0: no morph";
    EXPECT_EQ(terrain_morph_factor(4.0001f * k_s, std::numeric_limits<float>::quiet_NaN(), 64.0f), 0.0f);
}

TEST(MorphTest, FullMorphIsTheCoarserLevel) {
    // Odd vertices land on the even one below; even ones and the corners stay.
    EXPECT_EQ(terrain_morph_coord(3.0f / 8.0f, 8.0f, 1.0f), 2.0f / 8.0f);
    EXPECT_EQ(terrain_morph_coord(4.0f / 8.0f, 8.0f, 1.0f), 4.0f / 8.0f);
    EXPECT_EQ(terrain_morph_coord(1.0f, 8.0f, 1.0f), 1.0f);
    EXPECT_EQ(terrain_morph_coord(0.0f, 8.0f, 1.0f), 0.0f);
    EXPECT_EQ(terrain_morph_coord(0.5f, 2.0f, 0.0f), 0.5f) << "no morph: untouched";
    // Inside a patch the first odd vertex slides up, onto level 4's first inside vertex.
    for (int i = 1; i < 8; ++i)
        EXPECT_EQ(terrain_morph_inside_coord(float(i) / 8.0f, 8.0f, 1.0f), float(i == 1 ? 2 : i - i % 2) / 8.0f) << i;
    EXPECT_EQ(terrain_morph_inside_coord(0.5f, 2.0f, 1.0f), 0.5f) << "level 2's centre stays (level 1 draws it too)";
    // Just above a band's end the profile of level 16 is that of level 8 just below it.
    const auto fine = edge(8.001f * k_s, 0.3f), coarse = edge(7.999f * k_s, 0.3f);
    ASSERT_EQ(fine.size(), 17u);
    ASSERT_EQ(coarse.size(), 9u);
    double d = 0;
    for (int s = 0; s <= 1024; ++s) d = std::max(d, std::abs(profile(fine, s / 1024.0) - profile(coarse, s / 1024.0)));
    EXPECT_LT(d, 0.01);
}

// The CPU twin of a camera crossing every level band. Without the morph the profile pops at
// each band's end by as much whatever the speed; with it the largest change per frame is a
// fraction of that and halves with the step: the profile moves continuously.
TEST(MorphTest, NoPopAcrossLevelBands) {
    const double pop = largest_jump(0.0f, 1e-3f), pop_slow = largest_jump(0.0f, 5e-4f);
    const double morphed = largest_jump(0.3f, 1e-3f), morphed_slow = largest_jump(0.3f, 5e-4f);
    std::printf("largest profile change per factor step of 0.1%% (0.05%%): %.4f (%.4f) without the morph, "
                "%.4f (%.4f) with it\n",
                pop, pop_slow, morphed, morphed_slow);
    EXPECT_GT(pop, 0.5);
    EXPECT_GT(pop_slow, 0.9 * pop) << "a pop does not shrink with the step";
    EXPECT_LT(morphed, pop / 8);
    EXPECT_LT(morphed_slow, 0.6 * morphed) << "a morph does";
}

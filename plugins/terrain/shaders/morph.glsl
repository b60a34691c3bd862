// Geomorphing of the tessellated variant, after CDLOD (Strugar 2009): the levels of detail are
// nested grids (powers of two), and over the last part of each level's range, as the factor
// falls towards the next coarser grid's, every odd vertex slides onto its even neighbour, so an
// edge has become the coarser one when the tessellator switches to it and the switch does not
// move it. In the dual GLSL/C++ subset of atoll/common.glsl (its rules apply): the CPU tests call
// what the control and evaluation stages run.
#ifndef TERRAIN_MORPH_GLSL
#define TERRAIN_MORPH_GLSL

#ifndef ATOLL_FN
#define ATOLL_FN
#endif

// The level ranges are a factor of 2 wide, centred (in log scale) on the powers of two: level L
// draws the factors (L / sqrt 2, L sqrt 2], so the mesh is on average as fine as the factors ask,
// at most sqrt 2 finer or coarser, and each level's vertices hold the coarser level's.
const float TERRAIN_MORPH_SCALE = 0.70710678f; // 1 / sqrt 2

// The factor in units of its level's range: (L / 2, L] for level L; at least 1 (NaN too).
ATOLL_FN float terrain_morph_scaled(float factor)
{
    float g = factor * TERRAIN_MORPH_SCALE;
    return g > 1.0f ? g : 1.0f;
}

// The tessellation level drawn for a factor: a power of two, 1 for factors up to sqrt 2, and
// at most the largest power of two within the policy's `max_level`, so a draw never holds more
// vertices than the policy's maximum level allows (atoll/tessellation.hpp's patches_per_draw).
ATOLL_FN float terrain_morph_level(float factor, float max_level)
{
    float level = pow(2.0f, -floor(-log2(terrain_morph_scaled(factor))));
    float top = pow(2.0f, floor(log2(max_level > 1.0f ? max_level : 1.0f)));
    return level < top ? level : top;
}

// How far the level drawn for `factor` has morphed towards the next coarser one, in [0, 1]:
// CDLOD's morph over the last `region` of the level's range, measured, as CDLOD does, in
// distance, which a screen-space factor falls with as 1 / distance. With g the factor scaled to
// (L / 2, L], q = L / g - 1 runs from 0 at the range's fine end to 1 at its coarse end, and the
// morph rises from 0 at q = 1 - region to 1 at q = 1. Level 1 has nothing coarser; a region of
// 0 (or NaN) morphs nothing: the plain power-of-two levels, which pop. At the top level there is
// no finer one to come from: q < 0, no morph.
ATOLL_FN float terrain_morph_factor(float factor, float region, float max_level)
{
    float level = terrain_morph_level(factor, max_level);
    if (!(region > 0.0f) || level < 2.0f) {
        return 0.0f;
    }
    float r = region < 1.0f ? region : 1.0f;
    float q = level / terrain_morph_scaled(factor) - 1.0f;
    return clamp((q - (1.0f - r)) / r, 0.0f, 1.0f);
}

// The coordinate c in [0, 1] of a vertex of a segment split into `level` equal parts (a power of
// two), morphed by `morph`: a vertex at an odd position slides towards the even one below it
// (CDLOD's direction, the same for both patches that share an edge), reaching it at morph 1, so
// the segment's vertices then lie on those of level / 2. No morph leaves c untouched.
ATOLL_FN float terrain_morph_coord(float c, float level, float morph)
{
    if (!(morph > 0.0f)) {
        return c;
    }
    float i = floor(c * level + 0.5f);
    float odd = i - 2.0f * floor(i * 0.5f);
    return (i - odd * morph) / level;
}

// The same for a coordinate of a patch's inside, whose vertices the tessellator places at
// 1 / level ... 1 - 1 / level (no patch shares them): the first odd one slides up instead, onto
// the first inside vertex of level / 2 (2 / level), so at morph 1 the inside vertices lie on
// the coarser level's inside ones rather than on the patch's edge. Level 2 keeps its one inside
// vertex: level 1 draws it too unless every edge is at level 1.
ATOLL_FN float terrain_morph_inside_coord(float c, float level, float morph)
{
    if (!(morph > 0.0f) || level < 4.0f) {
        return c;
    }
    float i = floor(c * level + 0.5f);
    float odd = i - 2.0f * floor(i * 0.5f);
    float direction = i < 1.5f ? -1.0f : 1.0f;
    return (i - direction * odd * morph) / level;
}

#endif // TERRAIN_MORPH_GLSL

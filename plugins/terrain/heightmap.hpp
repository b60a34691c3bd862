// CPU side of the terrain: decoding heightmap pixels into normalised heights, and normals by
// the same shared GLSL the GPU runs (shaders/atoll/heightfield.glsl compiled as C++). No GL
// here, so the plugin and its tests share it.
#pragma once

#include "atoll/glsl.hpp"

#define ATOLL_FN inline
namespace atl::glsl {
#include "atoll/heightfield.glsl"
} // namespace atl::glsl
#undef ATOLL_FN

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace atl::terrain {

enum class Encoding { greyscale = 0, terrain_rgb = 1 };

struct Heights {
    uint32_t width = 0, height = 0;
    std::vector<float> values; // row-major, top row first, each in [0, 1]
    // The range the [0, 1] values stand for: metres for float and Terrain-RGB sources, the
    // stored fraction for integer greyscale (which is used as is, so 8/16-bit images keep 0).
    double low = 0, high = 1;
    uint64_t voids = 0;            // NaN, infinite or nodata texels, filled with the lowest valid height
    float at(int x, int z) const { // clamped to the edge
        x = std::clamp(x, 0, int(width) - 1);
        z = std::clamp(z, 0, int(height) - 1);
        return values[size_t(z) * width + size_t(x)];
    }
};

// `pixels` holds width*height*channels floats as the host's image service lends them.
// Throws std::runtime_error naming `name` when nothing usable is left.
inline Heights decode(const float *pixels, uint32_t width, uint32_t height, uint32_t channels, bool is_float,
                      Encoding encoding, uint32_t channel, double nodata, const std::string &name) {
    if (!pixels || width == 0 || height == 0 || channels == 0)
        throw std::runtime_error(name + ": the heightmap is empty");
    if (encoding == Encoding::terrain_rgb && channels < 3)
        throw std::runtime_error(name + ": encoding terrain_rgb needs 3 channels (R, G, B) but the image has " +
                                 std::to_string(channels) + "; use encoding greyscale");
    if (encoding == Encoding::greyscale && channel >= channels)
        throw std::runtime_error(name + ": channel " + std::to_string(channel) + " does not exist (the image has " +
                                 std::to_string(channels) + "); pick a channel below " + std::to_string(channels));
    Heights h;
    h.width = width;
    h.height = height;
    const size_t count = size_t(width) * height;
    std::vector<double> metres(count);
    const bool absolute = is_float || encoding == Encoding::terrain_rgb;
    double lo = INFINITY, hi = -INFINITY;
    for (size_t k = 0; k < count; ++k) {
        const float *p = pixels + k * channels;
        double v;
        if (encoding == Encoding::terrain_rgb) {
            // Web map tiles: h = (R*65536 + G*256 + B) * 0.1 - 10000 with 8-bit R, G, B.
            auto byte = [](float c) { return std::round(std::clamp(double(c), 0.0, 1.0) * 255.0); };
            v = (byte(p[0]) * 65536.0 + byte(p[1]) * 256.0 + byte(p[2])) * 0.1 - 10000.0;
        } else {
            v = p[channel];
        }
        // Voids are never heights: a -32768 pit would tear the mesh down to the abyss.
        if (!std::isfinite(v) || v == nodata || std::abs(v) > 1e30) {
            v = NAN;
            ++h.voids;
        } else {
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
        metres[k] = v;
    }
    if (h.voids == count)
        throw std::runtime_error(name + ": every texel is a void (NaN, infinite or the nodata value " +
                                 std::to_string(nodata) + "); check the nodata parameter and the channel");
    if (!absolute) lo = std::min(lo, 0.0), hi = std::max(hi, 1.0); // integer greyscale: [0, 1] as stored
    h.low = lo;
    h.high = hi;
    const double range = hi - lo;
    h.values.resize(count);
    for (size_t k = 0; k < count; ++k) {
        const double v = std::isnan(metres[k]) ? lo : metres[k];
        // A flat file (range 0) is flat at height 0, not 0/0.
        h.values[k] = range > 0 ? float((v - lo) / range) : 0.0f;
    }
    return h;
}

enum class NormalMethod { cross_products = 0, central = 1, central_clamp = 2 };

// Normal at texel (x, z) of a terrain `world_size` across (both directions: a non-square
// heightmap is stretched over the square) with heights values * height_scale.
inline glm::vec3 normal_at(const Heights &h, int x, int z, float world_size, float height_scale, NormalMethod m) {
    const int w = int(h.width), n = int(h.height);
    const float dx = w > 1 ? world_size / float(w - 1) : 0.0f;
    const float dz = n > 1 ? world_size / float(n - 1) : 0.0f;
    auto H = [&](int i, int j) { return h.at(i, j) * height_scale; };
    if (m == NormalMethod::cross_products) {
        if (!(dx > 0.0f) && !(dz > 0.0f)) return {0, 1, 0};
        return glsl::heightfield_normal_cross_products(H(x, z), H(x - 1, z), H(x + 1, z), H(x, z - 1), H(x, z + 1),
                                                       std::max(dx, 1e-30f), std::max(dz, 1e-30f));
    }
    const int method = int(m);
    const float sx =
        glsl::heightfield_slope(H(x - 2, z), H(x - 1, z), H(x, z), H(x + 1, z), H(x + 2, z), x, w, dx, method);
    const float sz =
        glsl::heightfield_slope(H(x, z - 2), H(x, z - 1), H(x, z), H(x, z + 1), H(x, z + 2), z, n, dz, method);
    return glsl::heightfield_normal(sx, sz);
}

// Lowest and highest height of each block x block texel tile of a heightmap (the last row and
// column of tiles clipped to the map): all the level of detail asks of the heights, kept in
// place of them (1/32 of their size at 8 x 8).
struct TileBounds {
    uint32_t width = 0, height = 0; // the heightmap's texels
    uint32_t block = 8, cols = 0, rows = 0;
    std::vector<float> lo, hi; // rows * cols, row-major
};

inline TileBounds tile_bounds(const Heights &h, uint32_t block = 8) {
    TileBounds t;
    t.width = h.width, t.height = h.height, t.block = std::max(block, 1u);
    t.cols = (h.width + t.block - 1) / t.block, t.rows = (h.height + t.block - 1) / t.block;
    t.lo.assign(size_t(t.cols) * t.rows, INFINITY);
    t.hi.assign(size_t(t.cols) * t.rows, -INFINITY);
    for (uint32_t z = 0; z < h.height; ++z)
        for (uint32_t x = 0; x < h.width; ++x) {
            const float v = h.values[size_t(z) * h.width + x];
            const size_t k = size_t(z / t.block) * t.cols + x / t.block;
            t.lo[k] = std::min(t.lo[k], v);
            t.hi[k] = std::max(t.hi[k], v);
        }
    return t;
}

// The heights (as the [0, 1] fractions stored) that patch (px, pz) of a patches x patches grid
// over the heightmap can show: its texels (edges at s = uv * (n - 1), the bilinear pairs on
// both sides) and the two beyond each side, where the normals' stencils reach, widened to
// whole tiles. lo == hi: the patch is flat, every point of it one plane with one normal
// (normals from heights only: not the analytic field's).
struct PatchRange {
    float lo = 0, hi = 0;
};
inline PatchRange patch_range(const TileBounds &t, int patches, int px, int pz) {
    auto span = [&](int p, uint32_t texels) {
        const double n1 = double(texels) - 1.0;
        const int first = int(std::floor(double(p) * n1 / patches)) - 2;
        const int last = int(std::ceil(double(p + 1) * n1 / patches)) + 2;
        return std::pair<uint32_t, uint32_t>(uint32_t(std::clamp(first, 0, int(texels) - 1)) / t.block,
                                             uint32_t(std::clamp(last, 0, int(texels) - 1)) / t.block);
    };
    const auto [x0, x1] = span(px, t.width);
    const auto [z0, z1] = span(pz, t.height);
    PatchRange r{INFINITY, -INFINITY};
    for (uint32_t z = z0; z <= z1; ++z)
        for (uint32_t x = x0; x <= x1; ++x) {
            r.lo = std::min(r.lo, t.lo[size_t(z) * t.cols + x]);
            r.hi = std::max(r.hi, t.hi[size_t(z) * t.cols + x]);
        }
    return r;
}

} // namespace atl::terrain

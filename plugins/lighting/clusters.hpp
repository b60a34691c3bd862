// Light assignment for clustered forward shading (Olsson, Billeter and Assarsson 2012; the
// CPU-side cell lists of Filament's froxels): the view frustum is cut into tiles across the
// screen and geometric depth slices, and each cell gets a bit for every ranged light whose
// sphere touches the cell's view-space box. The lit shader finds its cell with
// glsl::cluster_index and loops over the set bits only, so a pixel pays for the lights that
// reach it. Conservative by construction: a cell's box contains the whole frustum cell (padded
// against the shader's rounding at cell borders), so a light is never missing where it shines.
#ifndef ATOLL_LIGHTING_CLUSTERS_HPP
#define ATOLL_LIGHTING_CLUSTERS_HPP

#include "atoll/lighting.hpp"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace atl::lighting {

// 16 x 9 tiles (80 px at 1280x720) by 24 slices: 3456 cells, 1 word each per 32 ranged lights.
constexpr uint32_t k_cluster_tiles_x = 16, k_cluster_tiles_y = 9, k_cluster_slices = 24;

struct Sphere {
    glm::vec3 center;
    float radius;
};

// The grid's size for `lights` ranged lights: tiles across, tiles up, slices, words per cell.
// It does not depend on the camera, so the host can size "lights.clusters" before the frame.
inline void cluster_dims(uint32_t lights, uint32_t dims[4]) {
    dims[0] = k_cluster_tiles_x, dims[1] = k_cluster_tiles_y, dims[2] = k_cluster_slices;
    dims[3] = std::max<uint32_t>(1, (lights + 31) / 32);
}

// The grid for a camera and `lights` ranged lights: header values the shader reads.
inline ClusterHeader cluster_header(const glm::mat4 &view, const glm::mat4 &projection, float near_plane,
                                    float far_plane, uint32_t lights) {
    ClusterHeader h{};
    const glm::mat4 vp = projection * view;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) h.view_projection[c * 4 + r] = vp[c][r];
    for (int c = 0; c < 4; ++c) h.view_depth[c] = -view[c][2]; // -z_view: distance in front of the eye
    const float n = std::max(near_plane, 1e-4f), f = std::max(far_plane, n * 1.001f);
    h.slicing[0] = n;
    h.slicing[1] = float(k_cluster_slices) / std::log2(f / n);
    cluster_dims(lights, h.dims);
    return h;
}

// One bit per (cell, light): words[cell * dims[3] + i / 32] bit i % 32 for lights[i]. `view`,
// `projection` and the header must be the same camera.
inline std::vector<uint32_t> assign_clusters(const ClusterHeader &h, const glm::mat4 &view, const glm::mat4 &projection,
                                             const std::vector<Sphere> &lights) {
    const uint32_t nx = h.dims[0], ny = h.dims[1], nz = h.dims[2], words = h.dims[3];
    std::vector<uint32_t> mask(size_t(nx) * ny * nz * words, 0u);
    const float n = h.slicing[0], per_log = h.slicing[1];
    auto slice_depth = [&](uint32_t s) { return n * std::exp2(float(s) / per_log); };

    // The ray through each tile corner, as view-space points at the near and far clip planes,
    // so a point at distance d along the view axis is found by interpolation (perspective or
    // orthographic alike).
    const glm::mat4 inv = glm::inverse(projection);
    std::vector<glm::vec3> ray0((nx + 1) * (ny + 1)), ray1(ray0.size());
    for (uint32_t y = 0; y <= ny; ++y)
        for (uint32_t x = 0; x <= nx; ++x) {
            const float ndc_x = 2.0f * float(x) / float(nx) - 1.0f, ndc_y = 2.0f * float(y) / float(ny) - 1.0f;
            const glm::vec4 a = inv * glm::vec4(ndc_x, ndc_y, -1.0f, 1.0f),
                            b = inv * glm::vec4(ndc_x, ndc_y, 1.0f, 1.0f);
            ray0[y * (nx + 1) + x] = glm::vec3(a) / a.w;
            ray1[y * (nx + 1) + x] = glm::vec3(b) / b.w;
        }
    auto at_depth = [&](size_t corner, float d) {
        const glm::vec3 a = ray0[corner], b = ray1[corner];
        const float t = (d + a.z) / (a.z - b.z); // -z grows from a to b
        return a + (b - a) * t;
    };
    // Each cell's view-space box, padded by a thousandth of its size against the shader
    // computing its cell in float from the other side of a border.
    std::vector<glm::vec3> lo(mask.size() / words), hi(lo.size());
    for (uint32_t z = 0; z < nz; ++z) {
        const float d0 = slice_depth(z), d1 = slice_depth(z + 1);
        for (uint32_t y = 0; y < ny; ++y)
            for (uint32_t x = 0; x < nx; ++x) {
                glm::vec3 mn(INFINITY), mx(-INFINITY);
                for (uint32_t cy = y; cy <= y + 1; ++cy)
                    for (uint32_t cx = x; cx <= x + 1; ++cx)
                        for (const float d : {d0, d1}) {
                            const glm::vec3 p = at_depth(cy * (nx + 1) + cx, d);
                            mn = glm::min(mn, p), mx = glm::max(mx, p);
                        }
                const glm::vec3 pad = (mx - mn) * 1e-3f + 1e-5f;
                const size_t cell = x + nx * (y + size_t(ny) * z);
                lo[cell] = mn - pad, hi[cell] = mx + pad;
            }
    }

    for (size_t i = 0; i < lights.size(); ++i) {
        const glm::vec3 c = glm::vec3(view * glm::vec4(lights[i].center, 1.0f));
        const float r = lights[i].radius, d = -c.z;
        if (!(r > 0.0f) || d + r < n || d - r > slice_depth(nz)) continue;
        // Slices the sphere's depth range touches.
        const auto slice_of = [&](float depth) {
            const float s = depth > n ? std::floor(std::log2(depth / n) * per_log) : 0.0f;
            return uint32_t(std::clamp(s, 0.0f, float(nz - 1)));
        };
        const uint32_t z0 = slice_of(d - r), z1 = slice_of(d + r);
        // Tiles: the projection of the sphere's box when all of it is in front of the eye,
        // else every tile (the test per cell still rejects the far ones).
        uint32_t x0 = 0, x1 = nx - 1, y0 = 0, y1 = ny - 1;
        if (d - r > n) {
            glm::vec2 mn(INFINITY), mx(-INFINITY);
            for (int k = 0; k < 8; ++k) {
                const glm::vec3 p = c + r * glm::vec3(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);
                const glm::vec4 q = projection * glm::vec4(p, 1.0f);
                const glm::vec2 ndc = glm::vec2(q) / q.w;
                mn = glm::min(mn, ndc), mx = glm::max(mx, ndc);
            }
            const auto tile = [](float ndc, uint32_t count) {
                const float t = std::floor((ndc * 0.5f + 0.5f) * float(count));
                return uint32_t(std::clamp(t, 0.0f, float(count - 1)));
            };
            if (mx.x < -1.0f || mn.x > 1.0f || mx.y < -1.0f || mn.y > 1.0f) continue;
            x0 = tile(mn.x, nx), x1 = tile(mx.x, nx), y0 = tile(mn.y, ny), y1 = tile(mx.y, ny);
        }
        const uint32_t word = uint32_t(i / 32), bit = 1u << (i % 32);
        for (uint32_t z = z0; z <= z1; ++z)
            for (uint32_t y = y0; y <= y1; ++y)
                for (uint32_t x = x0; x <= x1; ++x) {
                    const size_t cell = x + nx * (y + size_t(ny) * z);
                    const glm::vec3 q = glm::clamp(c, lo[cell], hi[cell]) - c;
                    if (glm::dot(q, q) <= r * r) mask[cell * words + word] |= bit;
                }
    }
    return mask;
}

} // namespace atl::lighting

#endif // ATOLL_LIGHTING_CLUSTERS_HPP

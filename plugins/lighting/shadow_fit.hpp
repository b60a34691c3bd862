// A directional light's orthographic shadow volume fitted to a world-space box (the union of the
// casters' bounds): the box's 8 corners in light space give the tightest x/y window and depth
// range that hold all of it. Header-only so the CPU tests check the plugin's own code.
#pragma once

#include "atoll/glsl.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace atl::lighting {

struct LightVolume {
    glm::mat4 view, projection;
    float near_plane, far_plane;
};

// The light looks along `dir` (zero = straight down). The eye sits one bounding-sphere radius
// behind the box centre, so every corner lies in front of it; the window and range are padded
// by a small fraction of the box so a caster's faces never sit exactly on a clip plane (and a
// flat box still gets a non-empty depth range).
//
// With `texels` > 0 (the map's size) the volume is snapped, so that a box that moves or changes
// size a little (an animated caster, every frame) maps the world onto the same texel grid and a
// still shadow edge does not shimmer: the window is a square whose side is quantised to steps of
// 2^(1/8) (so its texel size, side / texels, changes only when the box outgrows a step), and the
// eye and the window's edges lie on whole texels of the light's rotation, which depends on `dir`
// alone. The square and the step cost up to 9% of the texel size against the tight window.
inline LightVolume fit_directional(glm::vec3 dir, glm::vec3 box_min, glm::vec3 box_max, uint32_t texels = 0) {
    const glm::vec3 d = atl::glsl::safe_normalize(dir, glm::vec3(0, -1, 0));
    const glm::vec3 up = std::abs(d.y) > 0.99f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
    const glm::vec3 center = 0.5f * (box_min + box_max);
    const float radius = std::max(0.5f * glm::length(box_max - box_min), 1e-3f);
    const float pad = 1e-3f * radius;
    LightVolume v;
    v.view = glm::lookAt(center - d * (2.0f * radius), center, up);
    auto light_space_box = [&](glm::vec3 &lo, glm::vec3 &hi) {
        lo = glm::vec3(INFINITY), hi = glm::vec3(-INFINITY);
        for (int k = 0; k < 8; ++k) {
            const glm::vec3 corner((k & 1) ? box_max.x : box_min.x, (k & 2) ? box_max.y : box_min.y,
                                   (k & 4) ? box_max.z : box_min.z);
            const glm::vec3 p = glm::vec3(v.view * glm::vec4(corner, 1.0f));
            lo = glm::min(lo, p), hi = glm::max(hi, p);
        }
    };
    glm::vec3 lo, hi;
    float left, right, bottom, top;
    if (texels == 0) {
        light_space_box(lo, hi);
        left = lo.x - pad, right = hi.x + pad, bottom = lo.y - pad, top = hi.y + pad;
    } else {
        // The rotation alone (an eye at the origin), then the eye moved to whole texels of it.
        const glm::mat4 rotation = glm::lookAt(glm::vec3(0.0f), d, up);
        v.view = rotation;
        light_space_box(lo, hi);
        const float n = float(texels);
        const float extent = std::max(hi.x - lo.x, hi.y - lo.y) + 2.0f * pad;
        // One texel of slack: the window's edge moves down to whole texels.
        const float side = std::exp2(std::ceil(8.0f * std::log2(extent * n / std::max(n - 1.0f, 1.0f))) / 8.0f);
        const float texel = side / n;
        glm::vec3 eye = glm::vec3(rotation * glm::vec4(center - d * (2.0f * radius), 1.0f));
        eye = glm::vec3(std::round(eye.x / texel), std::round(eye.y / texel), std::round(eye.z / texel)) * texel;
        v.view[3] = glm::vec4(-eye, 1.0f); // the rotation has no translation of its own
        lo -= eye, hi -= eye;
        left = std::floor((lo.x - pad) / texel) * texel, right = left + side;
        bottom = std::floor((lo.y - pad) / texel) * texel, top = bottom + side;
    }
    // View space looks down -z: the nearest corner has the largest z.
    v.near_plane = std::max(-hi.z - pad, 0.0f);
    v.far_plane = -lo.z + pad;
    v.projection = glm::ortho(left, right, bottom, top, v.near_plane, v.far_plane);
    return v;
}

} // namespace atl::lighting

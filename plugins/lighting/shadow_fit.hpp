// A directional light's orthographic shadow volume fitted to a world-space box (the union of the
// casters' bounds): the box's 8 corners in light space give the tightest x/y window and depth
// range that hold all of it. Header-only so the CPU tests check the plugin's own code.
#pragma once

#include "atoll/glsl.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace atl::lighting {

struct LightVolume {
    glm::mat4 view, projection;
    float near_plane, far_plane;
};

// The light looks along `dir` (zero = straight down). The eye sits one bounding-sphere radius
// behind the box centre, so every corner lies in front of it; the window and range are padded
// by a small fraction of the box so a caster's faces never sit exactly on a clip plane (and a
// flat box still gets a non-empty depth range).
inline LightVolume fit_directional(glm::vec3 dir, glm::vec3 box_min, glm::vec3 box_max) {
    const glm::vec3 d = atl::glsl::safe_normalize(dir, glm::vec3(0, -1, 0));
    const glm::vec3 up = std::abs(d.y) > 0.99f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
    const glm::vec3 center = 0.5f * (box_min + box_max);
    const float radius = std::max(0.5f * glm::length(box_max - box_min), 1e-3f);
    LightVolume v;
    v.view = glm::lookAt(center - d * (2.0f * radius), center, up);
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (int k = 0; k < 8; ++k) {
        const glm::vec3 corner((k & 1) ? box_max.x : box_min.x, (k & 2) ? box_max.y : box_min.y,
                               (k & 4) ? box_max.z : box_min.z);
        const glm::vec3 p = glm::vec3(v.view * glm::vec4(corner, 1.0f));
        lo = glm::min(lo, p), hi = glm::max(hi, p);
    }
    const float pad = 1e-3f * radius;
    // View space looks down -z: the nearest corner has the largest z.
    v.near_plane = std::max(-hi.z - pad, 0.0f);
    v.far_plane = -lo.z + pad;
    v.projection = glm::ortho(lo.x - pad, hi.x + pad, lo.y - pad, hi.y + pad, v.near_plane, v.far_plane);
    return v;
}

} // namespace atl::lighting

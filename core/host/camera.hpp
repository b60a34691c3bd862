#pragma once

#include "atoll/plugin.h"
#include "scene/scene_file.hpp"

namespace atl::host {

// View and projection (GL clip space, depth -1..1) from the scene's look-at camera. A camera
// whose target equals its position, or whose up is parallel to the view, still gets a finite
// basis.
atoll_camera make_camera(const scene::Camera &camera, uint32_t width, uint32_t height);

// The camera at scene time `time`: its path's pose there, or the camera as it is without one.
// The result has no path.
scene::Camera camera_at(const scene::Camera &camera, double time);

} // namespace atl::host

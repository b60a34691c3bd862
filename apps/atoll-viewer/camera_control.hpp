// The reference scene's two cameras over the scene's look-at camera: orbit around the target,
// and a free-fly camera (WASD + mouse). Both edit host.settings().camera, so a save writes them.
#pragma once

#include "input_queue.hpp"
#include "scene/scene_file.hpp"

namespace atl::viewer {

enum class CameraMode { orbit, fly };

struct CameraInput {
    float mouse_dx = 0, mouse_dy = 0, wheel = 0;
    bool rotate = false, pan = false; // left / right button held over the scene
    float move[3] = {0, 0, 0};        // fly: right, up, forward in [-1, 1]
    bool fast = false;
};

// Mouse and keys of this frame's input unless the GUI wants them. A key held with Ctrl or Alt,
// or pressed in such a chord (Ctrl+S), is a shortcut and never moves the camera.
CameraInput read_input(const FrameInput &input, CameraMode mode, bool gui_has_mouse, bool gui_has_keys);

// Moves the camera; `speed` is in world units per second for the fly camera.
void update_camera(scene::Camera &camera, CameraMode mode, const CameraInput &in, double dt, float speed);

} // namespace atl::viewer

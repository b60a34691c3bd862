#include "camera_control.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>

namespace atl::viewer {
namespace {

constexpr float k_radians_per_pixel = 0.005f;
constexpr float k_max_pitch = 1.55f; // just short of straight up, where look-at has no basis

glm::vec3 v(const std::array<float, 3> &a) { return {a[0], a[1], a[2]}; }
std::array<float, 3> a(const glm::vec3 &x) { return {x.x, x.y, x.z}; }

// Yaw and pitch of a direction about the camera's up axis (+y in every scene so far).
void to_angles(const glm::vec3 &d, float &yaw, float &pitch) {
    const float len = glm::length(d);
    yaw = std::atan2(d.x, -d.z);
    pitch = len > 0 ? std::asin(std::clamp(d.y / len, -1.0f, 1.0f)) : 0.0f;
}
glm::vec3 from_angles(float yaw, float pitch) {
    return {std::sin(yaw) * std::cos(pitch), std::sin(pitch), -std::cos(yaw) * std::cos(pitch)};
}

} // namespace

CameraInput read_input(const FrameInput &input, CameraMode mode, bool gui_has_mouse, bool gui_has_keys) {
    CameraInput in;
    const ImGuiIO &io = ImGui::GetIO();
    if (!gui_has_mouse) {
        in.mouse_dx = io.MouseDelta.x;
        in.mouse_dy = io.MouseDelta.y;
        in.wheel = io.MouseWheel;
        in.rotate = mode == CameraMode::orbit ? io.MouseDown[0] : io.MouseDown[1];
        in.pan = mode == CameraMode::orbit && io.MouseDown[1];
    }
    // A mouse delta of FLT_MAX marks "no previous position" in ImGui.
    if (std::abs(in.mouse_dx) > 1e6f || std::abs(in.mouse_dy) > 1e6f) in.mouse_dx = in.mouse_dy = 0;
    if (!gui_has_keys && mode == CameraMode::fly) {
        auto key = [&](int k) { return input.plain(k) ? 1.0f : 0.0f; };
        in.move[0] = key(GLFW_KEY_D) - key(GLFW_KEY_A);
        in.move[1] = key(GLFW_KEY_E) - key(GLFW_KEY_Q);
        in.move[2] = key(GLFW_KEY_W) - key(GLFW_KEY_S);
        in.fast = input.shift();
    }
    return in;
}

void update_camera(scene::Camera &camera, CameraMode mode, const CameraInput &in, double dt, float speed) {
    // Untouched input leaves the camera bit-identical, so a save does not write a "moved" camera.
    const bool moving = in.move[0] != 0 || in.move[1] != 0 || in.move[2] != 0;
    const bool dragging = (in.rotate || in.pan) && (in.mouse_dx != 0 || in.mouse_dy != 0);
    if (!moving && !dragging && in.wheel == 0) return;
    glm::vec3 position = v(camera.position), target = v(camera.target);
    glm::vec3 offset = position - target;
    float distance = std::max(glm::length(offset), 1e-3f);
    float yaw, pitch;
    if (mode == CameraMode::orbit) {
        // Angles of the view direction; the camera sits at target - direction * distance.
        to_angles(-offset, yaw, pitch);
        if (in.rotate) {
            yaw += in.mouse_dx * k_radians_per_pixel;
            pitch = std::clamp(pitch + in.mouse_dy * k_radians_per_pixel, -k_max_pitch, k_max_pitch);
        }
        distance *= std::pow(0.9f, in.wheel);
        const glm::vec3 dir = from_angles(yaw, pitch);
        if (in.pan) {
            const glm::vec3 right = glm::normalize(glm::cross(dir, glm::vec3(0, 1, 0)));
            const glm::vec3 up = glm::cross(right, dir);
            target += (-in.mouse_dx * right + in.mouse_dy * up) * (distance * 0.002f);
        }
        position = target - dir * distance;
    } else {
        to_angles(target - position, yaw, pitch);
        if (in.rotate) {
            yaw += in.mouse_dx * k_radians_per_pixel;
            pitch = std::clamp(pitch - in.mouse_dy * k_radians_per_pixel, -k_max_pitch, k_max_pitch);
        }
        const glm::vec3 dir = from_angles(yaw, pitch);
        const glm::vec3 right = glm::normalize(glm::cross(dir, glm::vec3(0, 1, 0)));
        const float step = speed * static_cast<float>(dt) * (in.fast ? 4.0f : 1.0f);
        position += (in.move[0] * right + in.move[1] * glm::vec3(0, 1, 0) + in.move[2] * dir) * step;
        target = position + dir * distance; // keeps the distance, so switching to orbit is smooth
    }
    camera.position = a(position);
    camera.target = a(target);
}

} // namespace atl::viewer

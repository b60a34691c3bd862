#include "host/camera.hpp"

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <cmath>
#include <cstring>

namespace atl::host {

atoll_camera make_camera(const scene::Camera &c, uint32_t width, uint32_t height) {
    const glm::vec3 eye(c.position[0], c.position[1], c.position[2]);
    glm::vec3 target(c.target[0], c.target[1], c.target[2]);
    glm::vec3 up(c.up[0], c.up[1], c.up[2]);
    glm::vec3 forward = target - eye;
    if (glm::dot(forward, forward) < 1e-20f) forward = glm::vec3(0, 0, -1);
    forward = glm::normalize(forward);
    if (glm::dot(up, up) < 1e-20f || glm::length(glm::cross(forward, glm::normalize(up))) < 1e-6f)
        up = std::abs(forward.y) < 0.99f ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1);
    const glm::mat4 view = glm::lookAt(eye, eye + forward, up);
    const float aspect = height ? static_cast<float>(width) / static_cast<float>(height) : 1.0f;
    const float fov = glm::radians(c.fov_y_degrees);
    const glm::mat4 projection = glm::perspective(fov, aspect, c.near_plane, c.far_plane);

    atoll_camera out;
    std::memset(&out, 0, sizeof out);
    std::memcpy(out.view, glm::value_ptr(view), sizeof out.view);
    std::memcpy(out.projection, glm::value_ptr(projection), sizeof out.projection);
    out.position[0] = eye.x;
    out.position[1] = eye.y;
    out.position[2] = eye.z;
    out.near_plane = c.near_plane;
    out.far_plane = c.far_plane;
    out.fov_y_radians = fov;
    return out;
}

scene::Camera camera_at(const scene::Camera &camera, double time) {
    scene::Camera out = camera;
    out.path = {};
    if (camera.path.empty()) return out;
    const scene::Pose pose = scene::sample(camera.path, time);
    out.position = pose.position;
    out.target = pose.target;
    return out;
}

} // namespace atl::host

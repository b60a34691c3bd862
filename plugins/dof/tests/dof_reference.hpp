// The reference for thin-lens depth of field: the scene rendered through the normal scene path
// (the depth of field disabled) by `samples` pinhole cameras spread over the aperture disc,
// each aimed at the point `focus` metres along the view axis, and averaged. Points on the
// focus plane land on the same pixel in every camera (exactly so on the axis; the cameras are
// turned, not sheared, so off the axis the plane of zero disparity bends by about
// (aperture / focus) * x^2, under 0.2 pixels at 160x90); a point at another depth traces the
// aperture's disc, the blur a thin lens gives it.
#pragma once

#include "host/host.hpp"
#include "image/image.hpp"

#include <glm/glm.hpp>

#include <cmath>

inline atl::image::Image accumulation_reference(atl::host::Engine &host, float aperture, float focus, int samples) {
    const auto camera = host.settings().camera;
    const glm::vec3 eye(camera.position[0], camera.position[1], camera.position[2]);
    const glm::vec3 target(camera.target[0], camera.target[1], camera.target[2]);
    const glm::vec3 forward = glm::normalize(target - eye);
    const glm::vec3 right = glm::normalize(glm::cross(forward, glm::vec3(camera.up[0], camera.up[1], camera.up[2])));
    const glm::vec3 up = glm::cross(right, forward);
    const glm::vec3 aim = eye + forward * focus;
    host.set_enabled("org.atoll.dof", false);
    const std::string output = host.settings().output;
    host.settings().output = "scene.color";
    atl::image::Image sum;
    for (int k = 0; k < samples; ++k) {
        // Vogel's spiral: evenly spread over the disc for any count.
        const float r = 0.5f * aperture * std::sqrt((static_cast<float>(k) + 0.5f) / static_cast<float>(samples));
        const float a = 2.39996323f * static_cast<float>(k);
        const glm::vec3 p = eye + right * (r * std::cos(a)) + up * (r * std::sin(a));
        host.settings().camera.position = {p.x, p.y, p.z};
        host.settings().camera.target = {aim.x, aim.y, aim.z};
        host.render_frame(0.0, static_cast<uint64_t>(k));
        const auto image = host.read_resource("scene.color");
        if (k == 0) {
            sum = image;
            continue;
        }
        for (size_t i = 0; i < sum.pixels.size(); ++i) sum.pixels[i] += image.pixels[i];
    }
    for (float &v : sum.pixels) v /= static_cast<float>(samples);
    host.settings().camera = camera;
    host.settings().output = output;
    host.set_enabled("org.atoll.dof", true);
    return sum;
}

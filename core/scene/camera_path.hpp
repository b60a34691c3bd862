// A camera path: keyed poses (position and target) over scene time, for fly-throughs. Pure
// arithmetic, no GL, so CPU tests check the same code every render uses.
#pragma once

#include <array>
#include <vector>

namespace atl::scene {

struct CameraKey {
    double time = 0.0; // seconds of scene time; strictly increasing along a path
    std::array<float, 3> position{};
    std::array<float, 3> target{};
    bool operator==(const CameraKey &) const = default;
};

enum class Interpolation {
    // Cubic Hermite whose tangent at a key is (next - previous) / (their time difference): the
    // Catmull-Rom spline generalised to unevenly spaced key times (uniform Catmull-Rom when they
    // are even). The velocity is continuous in time, which is what a viewer sees as smooth.
    catmull_rom,
    linear,
};

struct CameraPath {
    std::vector<CameraKey> keys; // empty = no path: the camera's own position and target
    Interpolation interpolation = Interpolation::catmull_rom;
    // Time wraps with the period last.time - first.time; the last key repeats the first.
    bool loop = false;
    bool empty() const { return keys.empty(); }
    bool operator==(const CameraPath &) const = default;
};

struct Pose {
    std::array<float, 3> position{};
    std::array<float, 3> target{};
};

// The pose at `time`. Without loop, times before the first key or after the last hold that
// key's pose; at a key's time the pose is that key's exactly (bit for bit). The path must have
// at least 2 keys in strictly increasing time (parse_scene checks scene files).
Pose sample(const CameraPath &path, double time);

} // namespace atl::scene

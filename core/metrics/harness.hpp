// The harness's inputs as data, parsed without a host or GL so the rules are unit-tested:
// `--knob` specifications for `atoll sweep`, and the stress catalogues (stress.json) that
// plugins ship beside their library for `atoll stress`.
#pragma once

#include "scene/scene_file.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace atl::metrics {

class HarnessError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// "plugin.param=v1,v2,ref:v3": the values to sweep, as text (the parameter's declaration,
// known only to the host, converts them); at most one carries "ref:", marking the reference.
struct KnobSpec {
    std::string plugin, param;
    std::vector<std::string> values;
    std::optional<size_t> reference; // index into values
    std::string full_name() const { return plugin + "." + param; }
};
KnobSpec parse_knob(std::string_view text); // HarnessError naming the problem and the syntax

// Every combination of one index per axis (axis k has counts[k] values), the last axis
// varying fastest. An axis with no values gives no combination.
std::vector<std::vector<size_t>> cartesian(const std::vector<size_t> &counts);

// A stress case in motion: `frames` frames, frame k at time + k * time_step, each with the
// case's "set", "every" and camera moved linearly from `from` (frame 0) to `to` (the last):
// numbers and arrays of numbers interpolate; both ends name the same keys. Every frame must
// pass the case's NaN, Inf and bound checks, and no frame may differ from the one before by
// more than `max_jump` (the mean over pixels of the mean |change| of R, G and B).
struct StressMotion {
    uint32_t frames = 0; // 0: not in motion
    double time_step = 0;
    double max_jump = 0;
    nlohmann::ordered_json from_set = nlohmann::ordered_json::object(), to_set = nlohmann::ordered_json::object();
    nlohmann::ordered_json from_every = nlohmann::ordered_json::object(), to_every = nlohmann::ordered_json::object();
    std::optional<scene::Camera> from_camera, to_camera;
};

// The JSON value a fraction t of the way from a to b (numbers, arrays and objects of numbers
// interpolate; any other value is a's). A scalar written as a whole number at both ends stays
// one, rounded (an integer or enum parameter); write 0.0 for a float that should not round.
nlohmann::ordered_json lerp_json(const nlohmann::ordered_json &a, const nlohmann::ordered_json &b, double t);
scene::Camera lerp_camera(const scene::Camera &a, const scene::Camera &b, double t);

// One stress case: parameter assignments (keys are the owning plugin's parameter names, or
// "plugin.param" for another plugin's), and what must happen.
struct StressCase {
    std::string plugin; // short name of the plugin whose file holds the case
    std::string name;
    std::string about;
    nlohmann::ordered_json set = nlohmann::ordered_json::object();
    bool expect_reject = false; // the host must refuse the assignments or the frame
    std::string message;        // reject: a substring the refusal must contain
    std::optional<std::pair<uint32_t, uint32_t>> size;
    std::optional<scene::Camera> camera; // replaces the scene's camera
    double bound = 0;                    // accept: every |value| of the output must be <= bound
    // The case's own plugin's entities: {"kind": {"param": value}} for every entity of the kind
    // the scene has, and {"kind": [{"name": N, "count": K, "param": value}]} for K new ones
    // (named N0..N(K-1) when K > 1).
    nlohmann::ordered_json every = nlohmann::ordered_json::object();
    nlohmann::ordered_json add = nlohmann::ordered_json::object();
    // Every other plugin disabled: an expectation about this plugin's output alone (the sky's
    // black image), which geometry drawn over it would break.
    bool alone = false;
    StressMotion motion;
    std::string full_name() const { return plugin + "." + name; }
};

// Parses a plugin's stress.json. `scene_camera` is the base a case's partial "camera" object
// is laid over. Errors read "FILE: cases[K] (NAME): what; what to do".
std::vector<StressCase> parse_stress_file(const std::string &text, const std::string &path, const std::string &plugin,
                                          const scene::Camera &scene_camera);

} // namespace atl::metrics

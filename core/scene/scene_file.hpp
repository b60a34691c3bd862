// Scene files: JSON that names plugins by id, their parameters, the camera and the output.
#pragma once

#include "scene/camera_path.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace atl::scene {

using Json = nlohmann::ordered_json;

struct SourcePos {
    int line = 0;   // 1-based; 0 = unknown
    int column = 0; // 1-based
};

// Message is "FILE:LINE:COLUMN: what is wrong; what to do".
class SceneError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct Camera {
    std::array<float, 3> position{0.0f, 2.0f, 10.0f};
    std::array<float, 3> target{0.0f, 0.0f, 0.0f};
    std::array<float, 3> up{0.0f, 1.0f, 0.0f};
    float fov_y_degrees = 60.0f;
    float near_plane = 0.1f;
    float far_plane = 1000.0f;
    // "path": when it has keys, position and target come from it at each frame's time
    // (camera_at); position and target above then hold its first key, for what reads one pose.
    CameraPath path;
};

struct PluginEntry {
    std::string name; // as written: "sky" or "org.example.foo"
    bool enabled = true;
    Json params = Json::object();   // parameter name -> JSON value, unvalidated
    Json entities = Json::object(); // kind -> [{"name": ..., param: value}], checked by the host
};

// Positions of every key and value, addressed by JSON pointer ("/plugins/sky/params/top").
// A position is that of the token's first character. Stored as a tree (each value under its
// parent's id and its own key or index), not by full pointer: a full pointer per value costs
// the square of the nesting depth, or of a long key's length times its members.
class PositionMap {
public:
    using Id = std::uint32_t;
    struct Entry {
        SourcePos value;
        SourcePos key; // line 0 for array elements and the root
    };
    // Records a value as child `token` (an object key as written, or an array index in
    // decimal) of `parent`; returns the id its own children are recorded under. The first call
    // records the root; its parent and token are ignored.
    Id add(Id parent, std::string token, SourcePos value, SourcePos key = {});
    const Entry *find(Id parent, const std::string &token) const; // nullptr when absent
    SourcePos at(const std::string &pointer) const;               // nearest known ancestor when absent
    // Position of the key naming the value at `pointer`; at(pointer) when it has none.
    SourcePos key_at(const std::string &pointer) const;

private:
    const Entry &resolve(const std::string &pointer, bool &complete) const;
    std::vector<Entry> entries_;
    std::unordered_map<std::string, Id> children_; // "<parent id>/<token>" -> id
};

struct Scene {
    std::string path; // for messages
    uint32_t width = 1280, height = 720;
    std::string output; // resource written to the image; "" = the host's post-processing chain
    double time = 0.0;
    Camera camera;
    std::vector<PluginEntry> plugins; // in file order
    // "presets": {"low": {"plugin.param": value, "plugin.kind[entity].param": value}}: named
    // sets of values applied over the plugins' (--preset NAME), in file order.
    struct Preset {
        std::string name;
        std::vector<std::pair<std::string, Json>> values; // key as written, value
    };
    std::vector<Preset> presets;
    Json document; // whole file, key order kept, for lossless saving
    PositionMap positions;

    // "path:line:col" of the value at `pointer` (just "path" when unknown); callers append
    // ": message".
    std::string where(const std::string &pointer) const;
    std::string where_key(const std::string &pointer) const; // same, for the key naming it
};

// Keys beginning with '_' are free for users and tools and are kept untouched; any other
// unknown key is an error that lists the known ones.
// Scene files are bounded input: larger or more deeply nested ones are refused (SceneError)
// before they cost memory or time; parsing is linear in the size.
constexpr std::size_t kMaxSceneBytes = std::size_t(16) << 20;
constexpr std::size_t kMaxSceneDepth = 64; // arrays and objects inside one another
Scene parse_scene(const std::string &text, const std::string &path_for_messages);
Scene load_scene_file(const std::string &path); // SceneError when unreadable or over the limits

// Escapes a key for use in a JSON pointer (RFC 6901).
std::string pointer_escape(const std::string &key);

} // namespace atl::scene

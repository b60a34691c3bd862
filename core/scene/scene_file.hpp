// Scene files: JSON that names plugins by id, their parameters, the camera and the output.
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <map>
#include <stdexcept>
#include <string>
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
};

struct PluginEntry {
    std::string name;     // as written: "sky" or "org.example.foo"
    bool enabled = true;
    Json params = Json::object(); // parameter name -> JSON value, unvalidated
    Json entities = Json::object(); // kind -> [{"name": ..., param: value}], checked by the host
};

// Positions of every key and value, addressed by JSON pointer ("/plugins/sky/params/top").
// A position is that of the token's first character.
class PositionMap {
public:
    void set(const std::string &pointer, SourcePos pos) { positions_[pointer] = pos; }
    void set_key(const std::string &pointer, SourcePos pos) { keys_[pointer] = pos; }
    SourcePos at(const std::string &pointer) const; // nearest known ancestor when absent
    // Position of the key naming the value at `pointer`; at(pointer) when it has none.
    SourcePos key_at(const std::string &pointer) const;
private:
    std::map<std::string, SourcePos> positions_, keys_;
};

struct Scene {
    std::string path; // for messages
    uint32_t width = 1280, height = 720;
    std::string output = "scene.color"; // resource written to the image
    double time = 0.0;
    Camera camera;
    std::vector<PluginEntry> plugins; // in file order
    Json document;                    // whole file, key order kept, for lossless saving
    PositionMap positions;

    // "path:line:col" of the value at `pointer` (just "path" when unknown); callers append
    // ": message".
    std::string where(const std::string &pointer) const;
    std::string where_key(const std::string &pointer) const; // same, for the key naming it
};

// Keys beginning with '_' are free for users and tools and are kept untouched; any other
// unknown key is an error that lists the known ones.
Scene parse_scene(const std::string &text, const std::string &path_for_messages);
Scene load_scene_file(const std::string &path); // SceneError when unreadable

// Escapes a key for use in a JSON pointer (RFC 6901).
std::string pointer_escape(const std::string &key);

} // namespace atl::scene

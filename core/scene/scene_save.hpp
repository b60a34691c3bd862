// Saving a scene without losing anything: what the user edited is merged into the document the
// file was parsed from, so keys the host does not know ('_' keys), key order and values nobody
// touched stay as they were; the file is replaced atomically.
#pragma once

#include "params/parameter.hpp"
#include "scene/scene_file.hpp"

#include <optional>
#include <string>
#include <vector>

namespace atl::scene {

struct ParamState {
    const params::ParamDecl *decl = nullptr; // for the JSON form and the default
    atoll_value value{};
    std::string text = {}; // STRING parameters
};

struct EntityState {
    std::string name;
    // Its name in the document being merged into ("" when added since): the object it keeps.
    std::string loaded_name = {};
    std::vector<ParamState> values = {};
};

struct KindState {
    std::string name;
    std::vector<EntityState> entities = {}; // in the host's order, which the file takes
};

struct PluginState {
    std::string name; // as the file names it ("sky"); plugins absent from the file are added
    bool enabled = true;
    std::vector<ParamState> params;
    std::vector<KindState> kinds = {};
};

struct SceneState {
    std::optional<Camera> camera; // merged when set
    std::vector<PluginState> plugins;
};

// `document` with the state merged in. A value already in the file is replaced only when it
// differs from the state; a key the file lacks is appended to its object only when the state
// differs from the default (so a save does not spell out every default); a plugin the file
// lacks is added only when it is disabled, has a non-default value or has entities.
// Entities: each kind's list is rebuilt in the state's order. An entity whose loaded_name
// names an object of the list keeps that object ('_' keys, key order, untouched values), with
// "name" updated after a rename; any other is a new object, "name" first, then its non-default
// values. Entities the state lacks are dropped; a kind the file lacks is added only when it
// has entities.
Json merge_state(const Json &document, const SceneState &state);

// Two-space indentation and a final newline, like the hand-written scenes.
std::string dump_scene(const Json &document);

// The text of `merged` made from the file's own text: only the values that differ from
// `original` (the document `original_text` parses to) are rewritten, in place; a member or
// entity added or removed is a text edit beside its neighbours, written on one line where they
// are. Everything else (order, '_' keys, spacing, number formatting) stays byte for byte. A
// text that is not `original`'s gets dump_scene(merged), as does a change no such edit covers
// (an object whose every member is replaced); the result always parses to `merged`.
std::string save_text(const std::string &original_text, const Json &original, const Json &merged);

// Writes through a temporary file in the same folder, flushed to disk, then renamed over the
// target, so a reader (or a crash) never sees half a file and a failed write keeps the old one.
// A symbolic link is followed and the file's permissions are kept. Throws SceneError naming
// the file and the cause.
void write_scene_file(const std::string &path, const std::string &text);

} // namespace atl::scene

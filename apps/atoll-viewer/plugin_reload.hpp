// Hot reload of plugin libraries and of their shaders.
//
// A rebuilt library is loaded from a copy under a fresh folder: glibc keeps a library with
// STB_GNU_UNIQUE symbols (C++ inline and template statics) mapped after dlclose, so opening
// the same path again could hand back the old code. The copy's folder gets a link named after
// the plugin id to the original resource folder, so the plugin still finds its shaders.
// The user's parameter values, entities and enable flag are re-applied to the new build; what it
// no longer declares is named in a warning. When it fails to load, the viewer runs without it,
// shows why, and tries again on the next rebuild.
#pragma once

#include "file_watch.hpp"
#include "host/host.hpp"

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace atl::viewer {

struct ReloadEvent {
    bool ok = true;
    std::string text;
};

class PluginReloader {
public:
    PluginReloader();
    ~PluginReloader(); // removes the copies (the host may still map them: Linux allows that)

    // Starts watching every loaded plugin's library and shaders (after a scene load).
    void track(host::Engine &host);
    // Polls the files; reloads what changed. Returns one line per reload or failure.
    std::vector<ReloadEvent> poll(host::Engine &host);
    // Unloads the plugin and loads a copy of its original library in its place.
    ReloadEvent reload(host::Engine &host, const std::string &id);

    struct Missing {
        std::string why; // the load error
        // Re-applied on success; a STRING parameter's value is its text.
        struct Value {
            params::ParamDecl decl;
            atoll_value value;
            std::string text;
        };
        std::vector<Value> values;
        bool enabled = true;
        // Entities in the scene file's form, re-applied through Engine::set_entities_json_lenient,
        // and copies of the kinds: their declarations (to save them while the plugin is missing)
        // and each entity's name in the scene file.
        nlohmann::ordered_json entities;
        std::vector<params::EntityKind> kinds;
    };
    // Plugins whose new build failed to load: shown in the window, kept for saving.
    const std::map<std::string, Missing> &missing() const { return missing_; }
    uint32_t reload_count() const { return reloads_; }
    // After a save wrote the scene file: the missing plugins' entities bear their current names there.
    void entities_saved();

private:
    struct Tracked {
        std::filesystem::path library; // the original, as built
        FileWatch library_watch;
        FileWatch shader_watch;
    };
    void watch_shaders(host::Engine &host, const std::string &id, Tracked &t);
    std::filesystem::path fresh_copy(const std::string &id, const std::filesystem::path &library);

    std::map<std::string, Tracked> tracked_;
    std::map<std::string, Missing> missing_;
    std::filesystem::path temp_root_;
    uint32_t generation_ = 0, reloads_ = 0;
};

} // namespace atl::viewer

#include "plugin_reload.hpp"

#include "util/log.hpp"

#include <algorithm>
#include <unistd.h>

namespace atl::viewer {

namespace fs = std::filesystem;

PluginReloader::PluginReloader()
    : temp_root_(fs::temp_directory_path() / ("atoll-viewer-" + std::to_string(::getpid()))) {}

PluginReloader::~PluginReloader() {
    std::error_code ec;
    fs::remove_all(temp_root_, ec);
}

void PluginReloader::watch_shaders(host::Engine &host, const std::string &id, Tracked &t) {
    // Includes are not listed per program, so every file of the shared library counts too.
    std::vector<fs::path> files = host.shader_files(id);
    for (const auto &dir : host.shader_dirs()) {
        std::error_code ec;
        for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
             it.increment(ec))
            if (it->is_regular_file(ec)) files.push_back(it->path());
    }
    t.shader_watch = FileWatch(std::move(files));
}

void PluginReloader::track(host::Engine &host) {
    tracked_.clear();
    missing_.clear();
    for (const auto *p : host.plugins()) {
        const fs::path library = host.library_path(p->id);
        if (library.empty()) continue; // linked in statically: nothing to reload
        // A copy we made ourselves is tracked under the original name already.
        Tracked t{library, FileWatch({library}), FileWatch()};
        watch_shaders(host, p->id, t);
        tracked_.emplace(p->id, std::move(t));
    }
}

fs::path PluginReloader::fresh_copy(const std::string &id, const fs::path &library) {
    const fs::path dir = temp_root_ / std::to_string(++generation_);
    fs::create_directories(dir);
    const fs::path copy = dir / library.filename();
    fs::copy_file(library, copy, fs::copy_options::overwrite_existing);
    // The host derives the resource folder from the library's folder: point it at the original.
    const fs::path resources = fs::absolute(library).parent_path() / id;
    std::error_code ec;
    if (fs::exists(resources, ec)) fs::create_directory_symlink(resources, dir / id);
    return copy;
}

namespace {
// Entities re-created from their JSON count as loaded under their current names; the next save
// must still find the objects they came from, under the names the file has.
void restore_loaded_names(host::Engine &host, const std::string &id, const std::vector<params::EntityKind> &saved) {
    for (const auto *kind : host.entity_kinds(id))
        for (const auto &old : saved)
            if (old.name() == kind->name())
                for (const auto &e : old.entities())
                    host.set_entity_loaded_name(id, kind->name(), e.name, e.loaded_name);
}
} // namespace

ReloadEvent PluginReloader::reload(host::Engine &host, const std::string &id) {
    auto it = tracked_.find(id);
    if (it == tracked_.end())
        return {false, "cannot reload '" + id + "': it was not loaded from a library file (static build?)"};
    Tracked &t = it->second;
    Missing saved;
    if (auto m = missing_.find(id); m != missing_.end()) {
        saved = m->second;
    } else {
        saved.enabled = host.enabled(id);
        for (const auto *decl : host.parameters(id))
            saved.values.push_back({*decl, host.parameter(id, decl->name),
                                    decl->type == ATOLL_PARAM_STRING ? host.string_parameter(id, decl->name) : ""});
        saved.entities = host.entities_json(id);
        for (const auto *kind : host.entity_kinds(id)) saved.kinds.push_back(*kind);
        try {
            host.unload(id);
        } catch (const std::exception &e) {
            return {false, "cannot reload '" + id + "': " + e.what()};
        }
    }
    try {
        host.load_file(fresh_copy(id, t.library));
    } catch (const std::exception &e) {
        saved.why = e.what();
        missing_[id] = saved;
        return {false, "reloading '" + id + "' failed; running without it until its next build: " + saved.why};
    }
    missing_.erase(id);
    // Values the new build still declares, with the same type, come back; the rest take its defaults.
    std::vector<std::string> dropped;
    for (const auto &[decl, value, text] : saved.values) {
        try {
            const auto now = host.parameters(id);
            const bool same = std::any_of(now.begin(), now.end(), [&, &d = decl](const params::ParamDecl *n) {
                return n->name == d.name && n->type == d.type;
            });
            if (!same) throw params::ParamError("not declared with that type any more");
            if (decl.type == ATOLL_PARAM_STRING) host.set_string_parameter(id, decl.name, text);
            else host.set_parameter(id, decl.name, value);
        } catch (const std::exception &e) {
            dropped.push_back(decl.full_name() + ": " + e.what());
        }
    }
    try {
        for (auto &line : host.set_entities_json_lenient(id, saved.entities)) dropped.push_back(std::move(line));
        restore_loaded_names(host, id, saved.kinds);
    } catch (const std::exception &e) { // the new build takes fewer entities of a kind than there were
        dropped.push_back("the entities of '" + id + "': " + e.what());
    }
    host.set_enabled(id, saved.enabled);
    watch_shaders(host, id, t);
    ++reloads_;
    if (!dropped.empty()) {
        std::string lines;
        for (const auto &d : dropped) lines += "\n  " + d;
        log::write(log::Level::warning, "reloaded '" + id +
                                            "', but its new build does not take these values; "
                                            "they were left out and the rest re-applied:" +
                                            lines);
    }
    return {true,
            "reloaded '" + id + "' from " + t.library.string() +
                (dropped.empty() ? std::string() : " (" + std::to_string(dropped.size()) + " value(s) left out)")};
}

void PluginReloader::entities_saved() {
    for (auto &[id, missing] : missing_)
        for (auto &kind : missing.kinds)
            for (auto &e : kind.entities_mutable()) e.loaded_name = e.name;
}

std::vector<ReloadEvent> PluginReloader::poll(host::Engine &host) {
    std::vector<ReloadEvent> out;
    for (auto &[id, t] : tracked_) {
        if (t.library_watch.changed()) {
            out.push_back(reload(host, id));
            continue;
        }
        if (missing_.count(id) || !t.shader_watch.changed()) continue;
        // The old programs stay in use unless every program of the plugin builds again.
        const std::string errors = host.check_shaders(id);
        if (!errors.empty()) {
            out.push_back({false, "shaders of '" + id + "' do not build; keeping the running ones:\n" + errors});
            continue;
        }
        auto event = reload(host, id);
        event.text += " (its shaders changed)";
        out.push_back(event);
    }
    for (const auto &e : out) log::write(e.ok ? log::Level::info : log::Level::error, e.text);
    return out;
}

} // namespace atl::viewer

// Applying a scene (scene::Scene) to the host: its plugins, settings, parameters, entities and
// presets, each refused value reported at its position in the scene file.
#include "host/host_impl.hpp"

#include <algorithm>

using atl::params::ParamError;
using atl::plugin::LoadError;

namespace atl::host {
namespace {

// Wraps a ParamError from `f` with the scene position of the value it is about.
template <class F>
void at(const scene::Scene *scene, const std::string &pointer, F &&f) {
    try {
        f();
    } catch (const ParamError &e) {
        if (!scene) throw;
        throw scene::SceneError(scene->where(pointer) + ": " + e.what());
    }
}

// Replaces the plugin's entities of every kind with those of `entities` (the scene file's
// {"kind": [{"name": ..., "param": value, ...}]}); kinds it omits end up empty. Built aside and
// swapped in, so an error leaves the entities as they were. An entity whose name existed keeps
// its id, so caches keyed on ids survive a re-applied scene. With `skipped`, unknown kinds and
// parameters and refused values are listed there and left out rather than thrown.
void apply_entities(atoll_host &p, const scene::Json &entities, const scene::Scene *scene, const std::string &base,
                    std::vector<std::string> *skipped = nullptr) {
    if (!entities.is_object())
        at(scene, base, [&] { throw ParamError("\"entities\" must be an object mapping kind names to lists"); });
    std::vector<params::EntityKind> next;
    for (const auto &k : p.kinds) {
        next.push_back(*k);
        next.back().clear();
    }
    for (const auto &[kind_name, list] : entities.items()) {
        if (kind_name.starts_with('_')) continue;
        const auto found =
            std::find_if(p.kinds.begin(), p.kinds.end(), [&](const auto &k) { return k->name() == kind_name; });
        if (found == p.kinds.end() && skipped) {
            skipped->push_back(p.short_name + "." + kind_name + ": the plugin declares no such entity kind now");
            continue;
        }
        const std::string kind_at = base + "/" + scene::pointer_escape(kind_name);
        at(scene, kind_at, [&] {
            if (found == p.kinds.end()) p.require_kind(kind_name); // throws, listing the kinds there are
            if (!list.is_array())
                throw ParamError((*found)->full_name() + " must be a list of entities [{\"name\": ..., ...}]");
        });
        auto &kind = next[static_cast<size_t>(found - p.kinds.begin())];
        for (size_t n = 0; n < list.size(); ++n) {
            const auto &item = list[n];
            const std::string item_at = kind_at + "/" + std::to_string(n);
            params::Entity *entity = nullptr;
            at(scene, item_at, [&] {
                if (!item.is_object() || !item.contains("name") || !item["name"].is_string())
                    throw ParamError(kind.full_name() + " entity " + std::to_string(n) +
                                     " must be an object with a \"name\" string");
            });
            at(scene, item_at + "/name", [&] { entity = &kind.add(item["name"].get<std::string>()); });
            entity->loaded_name = entity->name;
            for (const auto &[key, value] : item.items()) {
                if (key == "name" || key.starts_with('_')) continue;
                auto set = [&] { entity->values.set_json(kind.schema(), kind.schema().index_of(key), value); };
                if (!skipped) {
                    at(scene, item_at + "/" + scene::pointer_escape(key), set);
                    continue;
                }
                try {
                    set();
                } catch (const ParamError &e) {
                    skipped->push_back(kind.full_name() + "[" + entity->name + "]." + key + ": " + e.what());
                }
            }
        }
    }
    for (size_t k = 0; k < next.size(); ++k) {
        for (auto &e : next[k].entities_mutable())
            if (const auto *old = p.kinds[k]->find_if_any(e.name)) e.id = old->id;
        next[k].touch();
        *p.kinds[k] = std::move(next[k]);
    }
    p.changed();
}

} // namespace

void Engine::apply_scene(const scene::Scene &scene) {
    settings_.width = scene.width;
    settings_.height = scene.height;
    settings_.output = scene.output;
    settings_.camera = scene.camera;
    if (!scene.path.empty()) impl_->scene_folder = std::filesystem::absolute(scene.path).parent_path();
    for (const auto &entry : scene.plugins) {
        const std::string pointer = "/plugins/" + scene::pointer_escape(entry.name);
        try {
            load_plugins({entry.name});
        } catch (const LoadError &e) {
            throw LoadError(e.kind(), scene.where(pointer) + ": " + e.what());
        }
        atoll_host &p = impl_->require(entry.name);
        p.enabled = entry.enabled;
        for (const auto &[key, value] : entry.params.items())
            at(&scene, pointer + "/params/" + scene::pointer_escape(key),
               [&] { p.values.set_json(p.schema, p.schema.index_of(key), value); });
        if (!entry.entities.empty() || !p.kinds.empty())
            apply_entities(p, entry.entities, &scene, pointer + "/entities");
        p.changed();
    }
    impl_->dirty = true;
}

void Engine::apply_preset(const scene::Scene &scene, const std::string &name) {
    const auto it = std::find_if(scene.presets.begin(), scene.presets.end(),
                                 [&](const scene::Scene::Preset &p) { return p.name == name; });
    if (it == scene.presets.end()) {
        std::string names;
        for (const auto &p : scene.presets) names += (names.empty() ? "" : ", ") + p.name;
        throw ParamError(
            scene.path + ": no preset '" + name + "'; " +
            (names.empty() ? "the scene declares none (\"presets\": {\"low\": {...}})" : "its presets: " + names));
    }
    const std::string base = "/presets/" + scene::pointer_escape(name);
    for (const auto &[key, value] : it->values)
        at(&scene, base + "/" + scene::pointer_escape(key), [&] {
            const auto a = params::parse_assignment(key + "=x"); // only the key is used; the value stays JSON
            if (a.kind.empty()) set_parameter_json(a.plugin, a.param, value);
            else set_entity_parameter_json(a.plugin, a.kind, a.entity, a.param, value);
        });
}

void Engine::set_entities_json(const std::string &plugin, const nlohmann::ordered_json &entities) {
    apply_entities(impl_->require(plugin), entities, nullptr, "");
}

std::vector<std::string> Engine::set_entities_json_lenient(const std::string &plugin,
                                                           const nlohmann::ordered_json &entities) {
    std::vector<std::string> skipped;
    apply_entities(impl_->require(plugin), entities, nullptr, "", &skipped);
    return skipped;
}

} // namespace atl::host

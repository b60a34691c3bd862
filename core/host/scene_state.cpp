#include "host/scene_state.hpp"

namespace atl::host {

std::string scene_name(const scene::Scene &scene, const std::string &id) {
    for (const auto &entry : scene.plugins)
        if (plugin::resolve_id(entry.name) == id) return entry.name;
    return plugin::short_name(id);
}

scene::KindState kind_state(const params::EntityKind &kind) {
    scene::KindState k{kind.name()};
    const auto &decls = kind.schema().decls();
    for (const auto &e : kind.entities()) {
        scene::EntityState state{e.name, e.loaded_name};
        for (size_t i = 0; i < decls.size(); ++i)
            state.values.push_back({&decls[i], e.values.values[i], e.values.texts[i]});
        k.entities.push_back(std::move(state));
    }
    return k;
}

scene::SceneState scene_state(const Engine &host, const scene::Scene &scene) {
    scene::SceneState state;
    const auto &c = host.settings().camera, &s = scene.camera;
    if (c.position != s.position || c.target != s.target || c.up != s.up || c.fov_y_degrees != s.fov_y_degrees ||
        c.near_plane != s.near_plane || c.far_plane != s.far_plane || c.path != s.path)
        state.camera = c;
    for (const auto *p : host.plugins()) {
        scene::PluginState ps{scene_name(scene, p->id), host.enabled(p->id), {}};
        for (const auto *decl : host.parameters(p->id))
            ps.params.push_back({decl, host.parameter(p->id, decl->name),
                                 decl->type == ATOLL_PARAM_STRING ? host.string_parameter(p->id, decl->name) : ""});
        for (const auto *kind : host.entity_kinds(p->id)) ps.kinds.push_back(kind_state(*kind));
        state.plugins.push_back(std::move(ps));
    }
    return state;
}

void entities_saved(Engine &host) {
    for (const auto *p : host.plugins())
        for (const auto *kind : host.entity_kinds(p->id))
            for (const auto &e : kind->entities()) host.set_entity_loaded_name(p->id, kind->name(), e.name, e.name);
}

} // namespace atl::host

// What a save merges into the scene file (scene/scene_save.hpp), read from a running host, so
// the viewer and the tests that check its saves build it the same way.
#pragma once

#include "host/host.hpp"
#include "scene/scene_save.hpp"

#include <string>

namespace atl::host {

// How `scene` names the plugin: its own spelling ("sky" or "org.atoll.sky"), else the short name.
std::string scene_name(const scene::Scene &scene, const std::string &id);
// The kind's entities with their names in the file and their values; points into `kind`.
scene::KindState kind_state(const params::EntityKind &kind);
// Every loaded plugin's enable flag, parameters and entities, and the camera where it moved
// from the scene's; points into the host, so use it before the host changes.
scene::SceneState scene_state(const Engine &host, const scene::Scene &scene);
// After a save wrote the scene file: each entity's object there now bears its current name.
void entities_saved(Engine &host);

} // namespace atl::host

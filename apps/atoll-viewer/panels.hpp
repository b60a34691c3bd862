// GUI panels generated from plugin parameters, and the C widget table custom panels draw with.
#pragma once

#include "host/host.hpp"

#include <imgui.h>

#include <map>
#include <string>

namespace atl::viewer {

// Dear ImGui behind the ABI's widget table: plugins never link ImGui nor share its context.
const atoll_widgets &widget_table();

// A message in a panel: wrapped at the panel's width, in `colour`, with a Copy button that puts
// the whole text on the clipboard. `id` tells its Copy button from the others.
void show_message(const char *id, const std::string &text, const ImVec4 &colour);
// Tests click what the panels show: with this on, each Copy button (and the wireframe
// checkbox) prints where it is,
// "atoll-viewer: item 'ID' at X,Y" (window pixels, its centre), when it appears, moves or its
// message changes, and a number's text entry prints "item 'FIELD' takes the keyboard" when it
// does, so keys are sent once they have somewhere to go.
void report_items(bool on);
// With report_items on: where the last item is drawn (its centre), printed when it moves or its
// text changes, for tests that click it.
void report_item(const std::string &id, const std::string &text = {});

// What an entity panel's buttons and fields do. The panels and --entity-action (the tests'
// way to press them) both go through perform(), so a scripted run tests the GUI's own path.
struct EntityAction {
    enum class Op { add, duplicate, rename, remove, set };
    Op op = Op::add;
    std::string plugin, kind;
    std::string entity = {};           // all but add
    std::string text = {};             // rename: the new name; set: the parameter
    nlohmann::ordered_json value = {}; // set: the scene-file form (a STRING's text)
};
// Carries the action out between frames; returns the name of the entity it created or renamed
// (add and duplicate pick a fresh one: "spot_light 2", "beach 2"). Throws params::ParamError
// with the host's message when the host refuses (a taken or invalid name, a value out of range).
std::string perform(host::Engine &host, const EntityAction &action);
// "add plugin.kind", "duplicate plugin.kind[name]", "rename plugin.kind[name]=new name",
// "delete plugin.kind[name]", "set plugin.kind[name].param=JSON"; UsageError naming the text
// and the forms when it is none of them.
EntityAction parse_entity_action(const std::string &text);

// What the panels keep between frames: the one rename field open, the one number being typed,
// and the last refusals.
struct PanelState {
    uint64_t renaming = 0; // entity id; 0 when no rename field is open
    std::string new_name;
    // The host's last refusal, shown beside what was refused: a kind ("lighting.spot_light", for
    // Add) or one of its entities by id ("lighting.spot_light#7"), so a rename does not lose it.
    std::string refused_at;
    std::string refusal;
    // A FLOAT, INT, VEC3 or DIRECTION field typed into (Ctrl+click or double-click on it): the
    // field, "plugin.param" or "plugin.kind[entity].param", and its text. The text is parsed by the
    // host's rules (params::from_string, "x,y,z" for vectors), so a refusal says why: not a
    // number, NaN or Inf, outside the range.
    std::string typing, typed;
    bool focus_typing = false; // the field takes the keyboard on the next frame
    std::string open_typing;   // --edit-field: open this field's text entry when it is drawn
    // The last refusal of each field, shown under it until the field takes a value.
    std::map<std::string, std::string> field_refusals;
};

// A collapsing section per plugin: enable toggle, its parameters, its entity kinds (Add, and a
// section per entity with Duplicate, Rename, Delete), its custom panels. A pass of the plugin
// that failed this frame is shown under its header, and under each entity its message names
// (quoted, as 'name'). Errors of custom panels go to `error`.
void draw_plugin_panels(host::Engine &host, PanelState &state, const std::vector<host::PassFailure> &failures,
                        std::string &error);

} // namespace atl::viewer

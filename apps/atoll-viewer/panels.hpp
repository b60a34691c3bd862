// GUI panels generated from plugin parameters, and the C widget table custom panels draw with.
#pragma once

#include "host/host.hpp"

#include <string>

namespace atl::viewer {

// Dear ImGui behind the ABI's widget table: plugins never link ImGui nor share its context.
const atoll_widgets &widget_table();

// One widget for a parameter; returns true and sets `value` when the user changed it.
bool edit_parameter(const params::ParamDecl &decl, atoll_value &value);
// A STRING parameter: a text field whose change counts on Enter (or leaving the field), so a
// heightmap path is not loaded at every keystroke.
bool edit_string(const params::ParamDecl &decl, std::string &text);

// A collapsing section per plugin: enable toggle, its parameters, its custom panels.
// Errors (a value the host refused, a throwing panel) go to `error`.
void draw_plugin_panels(host::Host &host, std::string &error);

} // namespace atl::viewer

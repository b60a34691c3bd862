#include "panels.hpp"

#include "options.hpp"
#include "util/log.hpp"

#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace atl::viewer {
namespace {

int w_slider(const char *label, float *value, float min, float max) {
    return ImGui::SliderFloat(label ? label : "?", value, min, max) ? 1 : 0;
}
int w_checkbox(const char *label, int *value) {
    bool b = value && *value;
    if (!value || !ImGui::Checkbox(label ? label : "?", &b)) return 0;
    *value = b ? 1 : 0;
    return 1;
}
int w_color(const char *label, float rgb[3]) {
    return rgb && ImGui::ColorEdit3(label ? label : "?", rgb, ImGuiColorEditFlags_Float) ? 1 : 0;
}
int w_combo(const char *label, int *current, const char *const *items, int count) {
    if (!current || !items || count <= 0) return 0;
    return ImGui::Combo(label ? label : "?", current, const_cast<const char **>(items), count) ? 1 : 0;
}
void w_text(const char *text) { ImGui::TextUnformatted(text ? text : ""); }

const atoll_widgets k_widgets = {sizeof(atoll_widgets), w_slider, w_checkbox, w_color, w_combo, w_text};

// ImGui's log sliders need a positive range; a declaration that asks for log scale without
// one gets a linear slider rather than an assert.
ImGuiSliderFlags slider_flags(const params::ParamDecl &d) {
    return (d.flags & ATOLL_PARAM_LOG_SCALE) && d.min > 0 ? ImGuiSliderFlags_Logarithmic : 0;
}

bool g_report_items = false;

// What the fields' labels did in the last frame, for --report-items: a label cut at the
// panel's edge is a layout fault a test can see.
struct LabelCounts {
    int beside = 0, own_line = 0, cut = 0;
    bool operator==(const LabelCounts &) const = default;
};
LabelCounts g_labels, g_labels_reported;
std::set<std::string> g_cut_reported;

// A label that does not fit left of its field at the panel's width goes on its own line above
// a field as wide as the panel; the widget then takes `id` ("##label") as its label.
class FieldLabel {
public:
    // `beside` false: the label never moves (a checkbox's stands right of its box).
    FieldLabel(const std::string &label, bool beside) : label_(label), id_(label) {
        if (!beside) return;
        const ImGuiStyle &style = ImGui::GetStyle();
        const float room = ImGui::GetContentRegionAvail().x - ImGui::CalcItemWidth() - style.ItemInnerSpacing.x;
        if (ImGui::CalcTextSize(label.c_str()).x <= room) return;
        ImGui::TextWrapped("%s", label.c_str());
        id_ = "##" + label;
        ImGui::PushItemWidth(-FLT_MIN);
        own_line_ = true;
    }
    // Runs once the field is drawn: the last item is the field with its label.
    ~FieldLabel() {
        if (own_line_) ImGui::PopItemWidth();
        if (!g_report_items) return;
        const float edge = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
        const float past = ImGui::GetItemRectMax().x - edge;
        if (past <= 1.0f) {
            ++(own_line_ ? g_labels.own_line : g_labels.beside);
            return;
        }
        ++g_labels.cut;
        if (g_cut_reported.insert(label_).second) {
            std::printf("atoll-viewer: label '%s' is cut at the panel's edge (%.0f px past it)\n", label_.c_str(),
                        past);
            std::fflush(stdout);
        }
    }
    FieldLabel(const FieldLabel &) = delete;
    FieldLabel &operator=(const FieldLabel &) = delete;
    const char *id() const { return id_.c_str(); }

private:
    std::string label_, id_;
    bool own_line_ = false;
};

// Direction as azimuth/elevation: two angles are easier to steer than three coupled numbers.
bool edit_direction(const char *label, float v[3]) {
    const float len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    float angles[2] = {0, 0};
    if (len > 0) {
        angles[0] = std::atan2(v[0], -v[2]) * 57.2957795f;
        angles[1] = std::asin(std::clamp(v[1] / len, -1.0f, 1.0f)) * 57.2957795f;
    }
    bool changed = false;
    ImGui::PushID(label);
    if (ImGui::SliderFloat2(FieldLabel("azimuth, elevation", true).id(), angles, -180.0f, 180.0f, "%.1f deg")) {
        const float az = angles[0] / 57.2957795f, el = std::clamp(angles[1], -90.0f, 90.0f) / 57.2957795f;
        const float r = len > 0 ? len : 1.0f;
        v[0] = r * std::sin(az) * std::cos(el);
        v[1] = r * std::sin(el);
        v[2] = -r * std::cos(az) * std::cos(el);
        changed = true;
    }
    ImGui::PopID();
    changed |= ImGui::DragFloat3(label, v, 0.01f, -1.0f, 1.0f, "%.3f", ImGuiSliderFlags_NoInput);
    return changed;
}

// The first "<base> N", counting from `first`, that no entity of the kind is named.
std::string fresh_name(const params::EntityKind &kind, const std::string &base, size_t first) {
    for (size_t n = first;; ++n) {
        std::string name = base + " " + std::to_string(n);
        const auto &es = kind.entities();
        if (std::none_of(es.begin(), es.end(), [&](const params::Entity &e) { return e.name == name; })) return name;
    }
}

const ImVec4 k_refusal(1.0f, 0.45f, 0.4f, 1.0f);

std::map<std::string, std::pair<std::pair<int, int>, std::string>> g_reported; // where each was last, and its text

// A refused value: under its field until the field takes one, and once in the log.
void refuse_field(PanelState &state, const std::string &field, const std::string &why) {
    state.field_refusals[field] = why;
    log::warning("refused: " + why);
}

void show_refusal(const PanelState &state, const std::string &at) {
    if (state.refused_at == at) show_message(at.c_str(), state.refusal, k_refusal);
}

// A number or vector typed as text: parsed and checked by the host's rules on Enter, refused with
// the reason; leaving the field (or Escape) closes it.
bool type_number(PanelState &state, const std::string &field, const params::ParamDecl &d, const char *label,
                 atoll_value &value) {
    std::vector<char> buffer(128, '\0');
    std::copy_n(state.typed.begin(), std::min(state.typed.size(), buffer.size() - 1), buffer.begin());
    if (state.focus_typing) {
        ImGui::SetKeyboardFocusHere();
        ImGui::SetScrollHereY();
        state.focus_typing = false;
    }
    const bool enter = ImGui::InputText(label, buffer.data(), buffer.size(),
                                        ImGuiInputTextFlags_EnterReturnsTrue | ImGuiInputTextFlags_AutoSelectAll);
    if (g_report_items && ImGui::IsItemActivated()) {
        std::printf("atoll-viewer: item '%s' takes the keyboard\n", field.c_str());
        std::fflush(stdout);
    }
    state.typed = buffer.data();
    if (enter) {
        try {
            value = params::from_string(d, state.typed);
            state.typing.clear();
            return true;
        } catch (const std::exception &e) {
            refuse_field(state, field, e.what());
            state.focus_typing = true; // stays open to be corrected
        }
    } else if (ImGui::IsItemDeactivated() && !state.focus_typing) {
        state.typing.clear();
    }
    return false;
}

// One widget for a parameter; true, with `value` set, when the user changed it.
bool edit_parameter(PanelState &state, const std::string &field, const params::ParamDecl &d, atoll_value &value) {
    const FieldLabel label(d.label.empty() ? d.name : d.label, d.type != ATOLL_PARAM_BOOL);
    const char *l = label.id();
    const bool ranged = d.has_range();
    // COLOR keeps ImGui's picker, whose text fields take only numbers in its range.
    const bool number = d.type == ATOLL_PARAM_FLOAT || d.type == ATOLL_PARAM_INT || d.type == ATOLL_PARAM_VEC3 ||
                        d.type == ATOLL_PARAM_DIRECTION;
    if (number && state.open_typing == field) {
        state.open_typing.clear();
        state.typing = field;
        state.typed = params::to_string(d, value);
        state.focus_typing = true;
    }
    if (number && state.typing == field) return type_number(state, field, d, l, value);
    bool changed = false;
    // ImGui's own Ctrl+click text entry drops what it cannot parse without a word; the viewer's
    // (type_number) says why.
    const ImGuiSliderFlags no_input = ImGuiSliderFlags_NoInput;
    switch (d.type) {
    case ATOLL_PARAM_FLOAT: {
        if (ranged) {
            changed = ImGui::SliderScalar(l, ImGuiDataType_Double, &value.f, &d.min, &d.max, "%.4g",
                                          slider_flags(d) | no_input);
        } else {
            const float speed = d.step > 0 ? static_cast<float>(d.step) : 0.01f;
            changed = ImGui::DragScalar(l, ImGuiDataType_Double, &value.f, speed, nullptr, nullptr, "%.4g", no_input);
        }
        break;
    }
    case ATOLL_PARAM_INT: {
        if (ranged) {
            const int64_t lo = static_cast<int64_t>(d.min), hi = static_cast<int64_t>(d.max);
            changed = ImGui::SliderScalar(l, ImGuiDataType_S64, &value.i, &lo, &hi, "%lld", slider_flags(d) | no_input);
        } else {
            changed = ImGui::DragScalar(l, ImGuiDataType_S64, &value.i, d.step > 0 ? static_cast<float>(d.step) : 1.0f,
                                        nullptr, nullptr, "%lld", no_input);
        }
        break;
    }
    case ATOLL_PARAM_BOOL: {
        bool b = value.i != 0;
        if ((changed = ImGui::Checkbox(l, &b))) value.i = b ? 1 : 0;
        break;
    }
    case ATOLL_PARAM_ENUM: {
        std::vector<const char *> names;
        for (const auto &n : d.enum_names) names.push_back(n.c_str());
        int current = static_cast<int>(value.i);
        if ((changed = ImGui::Combo(l, &current, names.data(), static_cast<int>(names.size())))) value.i = current;
        break;
    }
    case ATOLL_PARAM_COLOR: {
        // Colours above 1 are light intensities: HDR lets the picker go there.
        const ImGuiColorEditFlags flags = ImGuiColorEditFlags_Float | (d.max > 1 ? ImGuiColorEditFlags_HDR : 0);
        changed = ImGui::ColorEdit3(l, value.v, flags);
        break;
    }
    case ATOLL_PARAM_DIRECTION: changed = edit_direction(l, value.v); break;
    default: {
        const float lo = ranged ? static_cast<float>(d.min) : 0.0f, hi = ranged ? static_cast<float>(d.max) : 0.0f;
        changed =
            ImGui::DragFloat3(l, value.v, d.step > 0 ? static_cast<float>(d.step) : 0.05f, lo, hi, "%.3f", no_input);
        break;
    }
    }
    if (number && ImGui::IsItemHovered() &&
        ((ImGui::IsMouseClicked(0) && ImGui::GetIO().KeyCtrl) || ImGui::IsMouseDoubleClicked(0))) {
        state.typing = field;
        state.typed = params::to_string(d, value);
        state.focus_typing = true;
        changed = false; // the click that opens the text entry does not also move the slider
    }
    if (!d.description.empty() && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", d.description.c_str());
    return changed;
}

// A STRING parameter: a text field whose change counts on Enter (or leaving the field), so a
// heightmap path is not loaded at every keystroke.
bool edit_string(const params::ParamDecl &d, std::string &text) {
    const FieldLabel label(d.label.empty() ? d.name : d.label, true);
    std::vector<char> buffer(params::kMaxStringLength + 1, '\0');
    std::copy_n(text.begin(), std::min(text.size(), params::kMaxStringLength), buffer.begin());
    ImGui::InputText(label.id(), buffer.data(), buffer.size());
    if (!d.description.empty() && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", d.description.c_str());
    if (!ImGui::IsItemDeactivatedAfterEdit()) return false;
    text = buffer.data();
    return true;
}

// A parameter of any type, STRING included, with the field's last refusal under it; true when
// the user changed it.
bool edit_value(PanelState &state, const std::string &field, const params::ParamDecl &decl, atoll_value &value,
                std::string &text) {
    const bool changed =
        decl.type == ATOLL_PARAM_STRING ? edit_string(decl, text) : edit_parameter(state, field, decl, value);
    const auto refusal = state.field_refusals.find(field);
    if (refusal != state.field_refusals.end()) show_message(field.c_str(), refusal->second, k_refusal);
    return changed;
}

// The rename field of the entity, open after its Rename button; true when the name is submitted.
bool rename_field(PanelState &state) {
    std::vector<char> buffer(256, '\0'); // longer than any valid name, so the host says why it is too long
    std::copy_n(state.new_name.begin(), std::min(state.new_name.size(), buffer.size() - 1), buffer.begin());
    bool submit = ImGui::InputText("new name", buffer.data(), buffer.size(), ImGuiInputTextFlags_EnterReturnsTrue);
    state.new_name = buffer.data();
    ImGui::SameLine();
    submit |= ImGui::SmallButton("OK");
    ImGui::SameLine();
    if (ImGui::SmallButton("Cancel")) state.renaming = 0;
    return submit;
}

// Each kind of the plugin: Add, then a section per entity built from the kind's schema.
void draw_entity_kinds(host::Engine &host, const std::string &id, PanelState &state,
                       const std::vector<const host::PassFailure *> &failures) {
    using Op = EntityAction::Op;
    // Carried out after the loop, which walks the list the action changes.
    std::optional<EntityAction> action;
    std::string action_at, action_field;
    for (const auto *kind : host.entity_kinds(id)) {
        const std::string &k = kind->name();
        ImGui::PushID(k.c_str());
        const std::string title =
            (kind->label().empty() ? k : kind->label()) + " (" + std::to_string(kind->entities().size()) + ")";
        const bool open = ImGui::TreeNodeEx("##kind", ImGuiTreeNodeFlags_DefaultOpen, "%s", title.c_str());
        if (!kind->description().empty() && ImGui::IsItemHovered())
            ImGui::SetTooltip("%s", kind->description().c_str());
        if (open) {
            if (ImGui::SmallButton("Add")) {
                action = EntityAction{Op::add, id, k};
                action_at = kind->full_name();
            }
            show_refusal(state, kind->full_name());
            const auto &decls = kind->schema().decls();
            for (const auto &e : kind->entities()) {
                const std::string at = kind->full_name() + "#" + std::to_string(e.id);
                const std::string fields = kind->full_name() + "[" + e.name + "].";
                ImGui::PushID(at.c_str());
                if (state.open_typing.starts_with(fields)) ImGui::SetNextItemOpen(true);
                const bool entity_open = ImGui::TreeNodeEx("##entity", ImGuiTreeNodeFlags_Framed, "%s", e.name.c_str());
                for (const auto *f : failures)
                    if (f->message.find("'" + e.name + "'") != std::string::npos)
                        show_message((at + f->pass).c_str(), "not drawn: " + f->message, k_refusal);
                if (entity_open) {
                    for (size_t i = 0; i < decls.size(); ++i) {
                        atoll_value value = e.values.values[i];
                        std::string text = e.values.texts[i];
                        if (!edit_value(state, fields + decls[i].name, decls[i], value, text)) continue;
                        const auto json = decls[i].type == ATOLL_PARAM_STRING ? nlohmann::ordered_json(text)
                                                                              : params::to_json(decls[i], value);
                        action = EntityAction{Op::set, id, k, e.name, decls[i].name, json};
                        action_at = at;
                        action_field = fields + decls[i].name;
                    }
                    if (ImGui::SmallButton("Duplicate")) {
                        action = EntityAction{Op::duplicate, id, k, e.name};
                        action_at = at;
                    }
                    ImGui::SameLine();
                    if (ImGui::SmallButton("Rename")) {
                        state.renaming = e.id;
                        state.new_name = e.name;
                    }
                    ImGui::SameLine();
                    if (ImGui::SmallButton("Delete")) {
                        action = EntityAction{Op::remove, id, k, e.name};
                        action_at = at;
                    }
                    if (state.renaming == e.id && rename_field(state)) {
                        action = EntityAction{Op::rename, id, k, e.name, state.new_name};
                        action_at = at;
                    }
                    show_refusal(state, at);
                    ImGui::TreePop();
                }
                ImGui::PopID();
            }
            ImGui::TreePop();
        }
        ImGui::PopID();
    }
    if (!action) return;
    try {
        perform(host, *action);
        if (action->op == Op::rename) state.renaming = 0;
        state.refused_at.clear();
        if (action->op == Op::set) state.field_refusals.erase(action_field);
    } catch (const std::exception &e) {
        if (action->op == Op::set) {
            refuse_field(state, action_field, e.what());
        } else {
            state.refused_at = action_at;
            state.refusal = e.what();
        }
    }
}

} // namespace

const atoll_widgets &widget_table() { return k_widgets; }

void report_items(bool on) { g_report_items = on; }

void show_message(const char *id, const std::string &text, const ImVec4 &colour) {
    ImGui::PushStyleColor(ImGuiCol_Text, colour);
    ImGui::TextWrapped("%s", text.c_str());
    ImGui::PopStyleColor();
    ImGui::PushID(id);
    if (ImGui::SmallButton("Copy")) ImGui::SetClipboardText(text.c_str());
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("copy the whole message");
    ImGui::PopID();
    report_item(id, text);
}

void report_item(const std::string &id, const std::string &text) {
    if (!g_report_items) return;
    const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
    const std::pair<int, int> at{static_cast<int>((lo.x + hi.x) / 2), static_cast<int>((lo.y + hi.y) / 2)};
    auto [it, fresh] = g_reported.try_emplace(id, at, text);
    if (!fresh && it->second.first == at && it->second.second == text) return;
    it->second = {at, text};
    std::printf("atoll-viewer: item '%s' at %d,%d\n", id.c_str(), at.first, at.second);
    std::fflush(stdout);
}

std::string perform(host::Engine &host, const EntityAction &a) {
    switch (a.op) {
    case EntityAction::Op::add: {
        const auto &kind = host.entity_kind(a.plugin, a.kind);
        const std::string name = fresh_name(kind, a.kind, kind.entities().size() + 1);
        host.add_entity(a.plugin, a.kind, name);
        return name;
    }
    case EntityAction::Op::duplicate: {
        const std::string copy = fresh_name(host.entity_kind(a.plugin, a.kind), a.entity, 2);
        host.duplicate_entity(a.plugin, a.kind, a.entity, copy);
        return copy;
    }
    case EntityAction::Op::rename: host.rename_entity(a.plugin, a.kind, a.entity, a.text); return a.text;
    case EntityAction::Op::remove: host.remove_entity(a.plugin, a.kind, a.entity); return {};
    case EntityAction::Op::set:
        host.set_entity_parameter_json(a.plugin, a.kind, a.entity, a.text, a.value);
        return a.entity;
    }
    return {};
}

EntityAction parse_entity_action(const std::string &text) {
    using Op = EntityAction::Op;
    auto refuse = [&](const std::string &why) {
        return UsageError("--entity-action '" + text + "': " + why +
                          "; expected add plugin.kind, duplicate plugin.kind[name], rename plugin.kind[name]=new, "
                          "delete plugin.kind[name] or set plugin.kind[name].param=JSON");
    };
    const auto space = text.find(' ');
    if (space == std::string::npos) throw refuse("no space after the verb");
    const std::string verb = text.substr(0, space), rest = text.substr(space + 1);
    try {
        if (verb == "add") {
            const auto dot = rest.rfind('.');
            if (dot == std::string::npos) throw refuse("no '.' between plugin and entity kind");
            return {Op::add, rest.substr(0, dot), rest.substr(dot + 1)};
        }
        if (verb == "duplicate" || verb == "delete") {
            const auto r = params::parse_entity_reference(rest);
            return {verb == "delete" ? Op::remove : Op::duplicate, r.plugin, r.kind, r.entity};
        }
        if (verb == "rename") {
            // A valid old name holds no ']' nor '=', so the first "]=" ends the reference.
            const auto end = rest.find("]=");
            if (end == std::string::npos) throw refuse("no ]= before the new name");
            const auto r = params::parse_entity_reference(rest.substr(0, end + 1));
            return {Op::rename, r.plugin, r.kind, r.entity, rest.substr(end + 2)};
        }
        if (verb == "set") {
            const auto a = params::parse_assignment(rest);
            if (a.kind.empty()) throw refuse("not an entity's parameter");
            return {Op::set, a.plugin, a.kind, a.entity, a.param, nlohmann::ordered_json::parse(a.value)};
        }
    } catch (const UsageError &) {
        throw;
    } catch (const std::exception &e) {
        throw refuse(e.what());
    }
    throw refuse("unknown verb '" + verb + "'");
}

void draw_plugin_panels(host::Engine &host, PanelState &state, const std::vector<host::PassFailure> &failures,
                        std::string &error) {
    g_labels = {};
    for (const auto *plugin : host.plugins()) {
        const std::string &id = plugin->id;
        std::vector<const host::PassFailure *> own;
        for (const auto &f : failures)
            if (f.plugin == id) own.push_back(&f);
        ImGui::PushID(id.c_str());
        bool on = host.enabled(id);
        if (ImGui::Checkbox("##enabled", &on)) host.set_enabled(id, on); // the graph recompiles
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("enable or disable %s (disabled passes do not run)", id.c_str());
        ImGui::SameLine();
        const std::string header = plugin->name + " (" + id + " " + plugin->version() + ")";
        if (ImGui::CollapsingHeader(header.c_str(), ImGuiTreeNodeFlags_DefaultOpen)) {
            if (!on) ImGui::TextDisabled("disabled: its passes do not run");
            for (const auto *f : own)
                show_message(f->pass.c_str(),
                             "pass '" + f->pass + "' failed; the frame renders without it: " + f->message, k_refusal);
            for (const auto *decl : host.parameters(id)) {
                const bool is_string = decl->type == ATOLL_PARAM_STRING;
                atoll_value value = host.parameter(id, decl->name);
                std::string text = is_string ? host.string_parameter(id, decl->name) : std::string();
                const std::string field = id + "." + decl->name;
                if (!edit_value(state, field, *decl, value, text)) continue;
                try {
                    if (is_string) host.set_string_parameter(id, decl->name, text);
                    else host.set_parameter(id, decl->name, value);
                    state.field_refusals.erase(field);
                } catch (const std::exception &e) {
                    refuse_field(state, field, e.what());
                }
            }
            draw_entity_kinds(host, id, state, own);
            const auto titles = host.panel_titles(id);
            for (size_t k = 0; k < titles.size(); ++k) {
                ImGui::PushID(static_cast<int>(k));
                if (ImGui::TreeNodeEx(titles[k].c_str(), ImGuiTreeNodeFlags_DefaultOpen)) {
                    try {
                        host.draw_panel(id, k, k_widgets);
                    } catch (const std::exception &e) {
                        error = e.what();
                    }
                    ImGui::TreePop();
                }
                ImGui::PopID();
            }
        }
        ImGui::PopID();
    }
    if (g_report_items && !(g_labels == g_labels_reported)) {
        g_labels_reported = g_labels;
        std::printf("atoll-viewer: labels: %d beside their field, %d on their own line, %d cut at the panel's edge\n",
                    g_labels.beside, g_labels.own_line, g_labels.cut);
        std::fflush(stdout);
    }
}

} // namespace atl::viewer

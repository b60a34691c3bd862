#include "panels.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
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
    if (ImGui::SliderFloat2("azimuth, elevation", angles, -180.0f, 180.0f, "%.1f deg")) {
        const float az = angles[0] / 57.2957795f, el = std::clamp(angles[1], -90.0f, 90.0f) / 57.2957795f;
        const float r = len > 0 ? len : 1.0f;
        v[0] = r * std::sin(az) * std::cos(el);
        v[1] = r * std::sin(el);
        v[2] = -r * std::cos(az) * std::cos(el);
        changed = true;
    }
    ImGui::PopID();
    changed |= ImGui::DragFloat3(label, v, 0.01f, -1.0f, 1.0f);
    return changed;
}

} // namespace

const atoll_widgets &widget_table() { return k_widgets; }

bool edit_parameter(const params::ParamDecl &d, atoll_value &value) {
    const std::string label = d.label.empty() ? d.name : d.label;
    const char *l = label.c_str();
    const bool ranged = d.has_range();
    bool changed = false;
    switch (d.type) {
    case ATOLL_PARAM_FLOAT: {
        if (ranged) {
            changed = ImGui::SliderScalar(l, ImGuiDataType_Double, &value.f, &d.min, &d.max, "%.4g", slider_flags(d));
        } else {
            const float speed = d.step > 0 ? static_cast<float>(d.step) : 0.01f;
            changed = ImGui::DragScalar(l, ImGuiDataType_Double, &value.f, speed, nullptr, nullptr, "%.4g");
        }
        break;
    }
    case ATOLL_PARAM_INT: {
        if (ranged) {
            const int64_t lo = static_cast<int64_t>(d.min), hi = static_cast<int64_t>(d.max);
            changed = ImGui::SliderScalar(l, ImGuiDataType_S64, &value.i, &lo, &hi, "%lld", slider_flags(d));
        } else {
            changed = ImGui::DragScalar(l, ImGuiDataType_S64, &value.i, d.step > 0 ? static_cast<float>(d.step) : 1.0f);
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
        if ((changed = ImGui::Combo(l, &current, names.data(), static_cast<int>(names.size()))))
            value.i = current;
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
        changed = ImGui::DragFloat3(l, value.v, d.step > 0 ? static_cast<float>(d.step) : 0.05f, lo, hi);
        break;
    }
    }
    if (!d.description.empty() && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", d.description.c_str());
    return changed;
}

bool edit_string(const params::ParamDecl &d, std::string &text) {
    const std::string label = d.label.empty() ? d.name : d.label;
    std::vector<char> buffer(params::kMaxStringLength + 1, '\0');
    std::copy_n(text.begin(), std::min(text.size(), params::kMaxStringLength), buffer.begin());
    ImGui::InputText(label.c_str(), buffer.data(), buffer.size());
    if (!d.description.empty() && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", d.description.c_str());
    if (!ImGui::IsItemDeactivatedAfterEdit()) return false;
    text = buffer.data();
    return true;
}

void draw_plugin_panels(host::Host &host, std::string &error) {
    for (const auto *plugin : host.plugins()) {
        const std::string &id = plugin->id;
        ImGui::PushID(id.c_str());
        bool on = host.enabled(id);
        if (ImGui::Checkbox("##enabled", &on)) host.set_enabled(id, on); // the graph recompiles
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("enable or disable %s (disabled passes do not run)", id.c_str());
        ImGui::SameLine();
        const std::string header = plugin->name + " (" + id + " " + plugin->version() + ")";
        if (ImGui::CollapsingHeader(header.c_str(), ImGuiTreeNodeFlags_DefaultOpen)) {
            if (!on) ImGui::TextDisabled("disabled: its passes do not run");
            for (const auto *decl : host.parameters(id)) {
                if (decl->type == ATOLL_PARAM_STRING) {
                    std::string text = host.string_parameter(id, decl->name);
                    if (!edit_string(*decl, text)) continue;
                    try {
                        host.set_string_parameter(id, decl->name, text);
                    } catch (const std::exception &e) {
                        error = e.what();
                    }
                    continue;
                }
                atoll_value value = host.parameter(id, decl->name);
                if (!edit_parameter(*decl, value)) continue;
                try {
                    host.set_parameter(id, decl->name, value);
                } catch (const std::exception &e) {
                    error = e.what();
                }
            }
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
}

} // namespace atl::viewer

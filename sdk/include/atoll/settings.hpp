// Parameters declared once: a plugin lists the members of its settings struct with their
// parameter descriptions, and reads the struct back as one snapshot, refreshed only when a
// value changed (by the host's generation counters, never by re-reading every value each
// frame). Entity kinds the same way: a struct per entity, a list of them per kind.
//
//     struct Look { float exposure; Curve curve; std::array<float, 3> tint; };
//     atl::Settings<Look> look_{host, {
//         atl::setting(&Look::exposure, atl::float_param("exposure", 1.0, 0.0, 64.0, "Scale.")),
//         atl::setting(&Look::curve, atl::enum_param("curve", k_curves, 0, "Tone curve.")),
//         atl::setting(&Look::tint, atl::vec3_param("tint", ATOLL_PARAM_COLOR, {1, 1, 1}, 0, 16)),
//     }};
//     ... each frame: const Look &s = look_.get();
//
// A member may be float or double (FLOAT), any integer or enum type (INT and ENUM), bool
// (BOOL), std::array<float, 3> or any type with three float members reachable by [] (VEC3,
// COLOR, DIRECTION) and std::string (STRING). The C ABI is unchanged: each setting is one
// add_parameter (or add_entity_parameter) call.
#ifndef ATOLL_SETTINGS_HPP
#define ATOLL_SETTINGS_HPP

#include "atoll/plugin.hpp"

#include <functional>
#include <initializer_list>
#include <string>
#include <type_traits>
#include <vector>

namespace atl {

// One member of S as a parameter: its description and how a value lands in the member.
template <class S>
struct Setting {
    atoll_param_desc desc;
    std::function<void(S &, const atoll_value &)> assign;      // every type but STRING
    std::function<void(S &, const std::string &)> assign_text; // STRING
};

namespace detail {
template <class T>
void assign_value(T &member, const atoll_value &v) {
    if constexpr (std::is_same_v<T, bool>) member = v.i != 0;
    else if constexpr (std::is_floating_point_v<T>) member = static_cast<T>(v.f);
    else if constexpr (std::is_integral_v<T> || std::is_enum_v<T>) member = static_cast<T>(v.i);
    else
        for (int k = 0; k < 3; ++k) member[k] = v.v[k];
}

template <class T>
constexpr bool settable(atoll_param_type type) {
    if constexpr (std::is_same_v<T, std::string>) return type == ATOLL_PARAM_STRING;
    else if constexpr (std::is_same_v<T, bool>) return type == ATOLL_PARAM_BOOL;
    else if constexpr (std::is_floating_point_v<T>) return type == ATOLL_PARAM_FLOAT;
    else if constexpr (std::is_integral_v<T> || std::is_enum_v<T>)
        return type == ATOLL_PARAM_INT || type == ATOLL_PARAM_ENUM;
    else return type == ATOLL_PARAM_VEC3 || type == ATOLL_PARAM_COLOR || type == ATOLL_PARAM_DIRECTION;
}

// A member's type against its description's: a mismatch is the plugin author's mistake,
// refused when the plugin declares it, naming the parameter.
template <class S>
void check_setting(const Setting<S> &s) {
    if (s.desc.type == ATOLL_PARAM_STRING ? !s.assign_text : !s.assign)
        throw Error(std::string("setting '") + (s.desc.name ? s.desc.name : "?") +
                        "': the member's C++ type does not hold the parameter's type; see atoll/settings.hpp",
                    ATOLL_ERROR_INVALID);
}
} // namespace detail

template <class S, class T>
Setting<S> setting(T S::*member, const atoll_param_desc &desc) {
    Setting<S> s{desc, {}, {}};
    if (!detail::settable<T>(desc.type)) return s; // refused by Settings, naming it
    if constexpr (std::is_same_v<T, std::string>)
        s.assign_text = [member](S &out, const std::string &text) { out.*member = text; };
    else s.assign = [member](S &out, const atoll_value &v) { detail::assign_value(out.*member, v); };
    return s;
}
// The plugin's own parameters as one S.
template <class S>
class Settings {
public:
    Settings(Host &host, std::vector<Setting<S>> list) : host_(&host), list_(std::move(list)) {
        for (const auto &s : list_) {
            detail::check_setting(s);
            params_.push_back(s.desc.type == ATOLL_PARAM_STRING
                                  ? host.add_string(s.desc.name, s.desc.default_string, s.desc.description)
                                  : host.add_parameter(s.desc)); // add_string: the v1 host's clear refusal
        }
    }
    // The values now; read from the host again only after a parameter changed.
    const S &get() {
        const uint64_t g = host_->params_generation();
        if (!read_ || g != read_at_) {
            for (size_t k = 0; k < list_.size(); ++k) {
                if (list_[k].assign_text) list_[k].assign_text(values_, host_->get_string(params_[k]));
                else list_[k].assign(values_, host_->get(params_[k]));
            }
            read_at_ = g;
            read_ = true;
            ++generation_;
        }
        return values_;
    }
    // Moves each time get() re-read the values: key caches of what is derived from them on it.
    uint64_t generation() {
        get();
        return generation_;
    }
    // The handle of the parameter bound to the k-th setting, for the SDK calls that take one.
    Param param(size_t k) const { return params_.at(k); }

private:
    Host *host_;
    std::vector<Setting<S>> list_;
    std::vector<Param> params_;
    S values_{};
    uint64_t read_at_ = 0, generation_ = 0;
    bool read_ = false;
};

// The entities of one kind, each as an E with its name.
template <class E>
class Entities {
public:
    struct Item {
        std::string name;
        uint64_t id = 0; // stable while the entity lives (renames keep it)
        E value{};
    };
    Entities(Host &host, const char *kind, uint32_t max_count, const char *description, std::vector<Setting<E>> list,
             const char *label = nullptr)
        : host_(&host), list_(std::move(list)) {
        kind_ = host.add_entity_kind(kind, max_count, description, label);
        for (const auto &s : list_) {
            detail::check_setting(s);
            params_.push_back(host.add_entity_parameter(kind_, s.desc));
        }
    }
    // The kind's entities now, in scene order; read again only after one was added, removed,
    // renamed or edited.
    const std::vector<Item> &get() {
        const uint64_t g = host_->entities_generation(kind_);
        if (!read_ || g != read_at_) {
            items_.clear();
            for (const Entity &e : host_->entities(kind_)) {
                Item item{e.name(), e.id(), {}};
                for (size_t k = 0; k < list_.size(); ++k) {
                    if (list_[k].assign_text) list_[k].assign_text(item.value, e.get_string(params_[k]));
                    else list_[k].assign(item.value, e.get(params_[k]));
                }
                items_.push_back(std::move(item));
            }
            read_at_ = g;
            read_ = true;
            ++generation_;
        }
        return items_;
    }
    uint64_t generation() {
        get();
        return generation_;
    }
    EntityKind kind() const { return kind_; }

private:
    Host *host_;
    EntityKind kind_{};
    std::vector<Setting<E>> list_;
    std::vector<Param> params_;
    std::vector<Item> items_;
    uint64_t read_at_ = 0, generation_ = 0;
    bool read_ = false;
};

} // namespace atl

#endif // ATOLL_SETTINGS_HPP

#include "plugin/plugin_id.hpp"

#include "atoll/plugin.h"
#include "util/printable.hpp"

#include <algorithm>

namespace atl::plugin {

static constexpr std::string_view k_default_prefix = "org.atoll.";

static std::string violation_of(std::string_view name, std::string_view id) {
    size_t offset = 0;
    const char *rule = atoll_plugin_id_error(id.data(), id.size(), &offset);
    if (!rule) return "";
    // An offset into the prefixed id points past the prefix the user did not write.
    if (id.size() != name.size()) offset = offset >= k_default_prefix.size() ? offset - k_default_prefix.size() : 0;
    std::string at;
    if (!name.empty()) {
        const size_t k = std::min(offset, name.size() - 1);
        at = " (byte " + std::to_string(k + 1) + ": '" + util::printable(name.substr(k, 1)) + "')";
    }
    return "'" + util::printable(name.substr(0, 200)) + (name.size() > 200 ? "..." : "") +
           "' is not a plugin id: " + rule + at + "; plugin ids are names such as sky or org.example.foo, never paths";
}

std::string id_violation(std::string_view name) {
    std::string message = violation_of(name, name);
    if (message.empty() && name.find('.') == std::string_view::npos)
        message = violation_of(name, std::string(k_default_prefix) + std::string(name));
    return message;
}

void require_valid_id(std::string_view name) {
    if (std::string message = id_violation(name); !message.empty()) throw LoadError(LoadErrorKind::invalid_id, message);
}

std::string resolve_id(const std::string &name) {
    require_valid_id(name);
    return name.find('.') == std::string::npos ? std::string(k_default_prefix) + name : name;
}

std::string short_name(const std::string &id) {
    return id.starts_with(k_default_prefix) ? id.substr(k_default_prefix.size()) : id;
}

std::string library_file_name(const std::string &id) { return id + ".so"; }

} // namespace atl::plugin

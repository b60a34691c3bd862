// Typed parameters, declared by plugins through atoll_param_desc and owned by the host.
#pragma once

#include "atoll/plugin.h"

#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace atl::params {

// Message says which parameter, what was given, and what is accepted.
class ParamError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Host-owned copy of a declaration: strings and arrays copied out of the plugin.
struct ParamDecl {
    std::string plugin; // short name used in scene files and --set (e.g. "sky")
    std::string name;
    atoll_param_type type = ATOLL_PARAM_FLOAT;
    atoll_value default_value{};
    double min = 0, max = 0, step = 0;
    uint32_t flags = 0;
    std::vector<std::string> enum_names;
    std::vector<std::pair<std::string, int64_t>> enum_aliases; // old name -> index into enum_names
    std::vector<std::string> aliases;                          // the parameter's former names
    std::string label, description;
    atoll_value reference_value{};
    std::vector<double> sweep_values;
    std::string default_string; // STRING only: its value is text, never an atoll_value

    bool has_range() const { return !(flags & ATOLL_PARAM_NO_RANGE) && !(min == 0 && max == 0); }
    std::string full_name() const { return plugin + "." + name; }
};

// A parameter or entity kind name: 1 to 64 bytes of [a-z0-9_], starting with a letter.
bool valid_name(const std::string &name);

// Copies a plugin's descriptor, honouring struct_size: fields beyond it take their zero
// default; a descriptor too small to hold the required fields, a bad name, an unknown type,
// a default out of range, or an enum without names is refused.
ParamDecl copy_declaration(const std::string &plugin, const atoll_param_desc *desc);

// Values are validated (type, range, finiteness, enum membership) before they are accepted.
atoll_value from_json(const ParamDecl &decl, const nlohmann::ordered_json &value);
atoll_value from_string(const ParamDecl &decl, std::string_view text); // for --set
nlohmann::ordered_json to_json(const ParamDecl &decl, const atoll_value &value);
std::string to_string(const ParamDecl &decl, const atoll_value &value);
void check_range(const ParamDecl &decl, const atoll_value &value);
const char *type_name(atoll_param_type type);

// STRING parameters: text of at most kMaxStringLength bytes with no control characters (a
// path or a name; a newline or NUL would be cut short or break the scene file's line:col).
// ParamError naming the parameter and what is wrong.
constexpr std::size_t kMaxStringLength = 4096;
std::string check_string(const ParamDecl &decl, std::string_view text);
std::string string_from_json(const ParamDecl &decl, const nlohmann::ordered_json &value);
// The from_json/from_string/to_json/to_string above refuse or never see a STRING parameter:
// its text travels beside atoll_value (which has a frozen size), through these.

// "plugin.param=value", or "plugin.kind[entity].param=value" for an entity's parameter (kind
// and entity empty for a plugin parameter). The plugin part may hold dots (an id).
struct Assignment {
    std::string plugin, kind, entity, param, value;
};
Assignment parse_assignment(std::string_view text);

// "plugin.kind[entity]", as --add and --remove name an entity.
struct EntityReference {
    std::string plugin, kind, entity;
};
EntityReference parse_entity_reference(std::string_view text);

} // namespace atl::params

// Typed parameters: copying plugin declarations across the ABI and validating values.
#include "params/parameter.hpp"

#include "plugin/plugin_id.hpp"

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <optional>
#include <type_traits>

namespace atl::params {
namespace {

using Json = nlohmann::ordered_json;

constexpr std::size_t kMaxNameLength = 64;
// A plugin must fill at least these: struct_size, name, type, default_value.
constexpr std::size_t kRequiredSize = offsetof(atoll_param_desc, default_value) + sizeof(atoll_value);
// int64_t's range as doubles: [-2^63, 2^63).
constexpr double kInt64Low = -9223372036854775808.0, kInt64High = 9223372036854775808.0;

template <typename T>
std::string format(T value) {
    char buffer[64];
    return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, value).ptr);
}

// The double whose shortest form is the float's, so 0.1f is written as 0.1, not 0.100000001.
double widen(float value) {
    const std::string text = format(value);
    double out = value;
    std::from_chars(text.data(), text.data() + text.size(), out);
    return out;
}

std::string shown(const Json &value) {
    if (value.is_number_float() && !std::isfinite(value.get<double>()))
        return format(value.get<double>()); // dump() would write null
    std::string text = value.dump(-1, ' ', true);
    return text.size() > 40 ? text.substr(0, 37) + "..." : text;
}

std::string quote(std::string_view text) { return Json(std::string(text)).dump(-1, ' ', true); }

[[noreturn]] void fail(const ParamDecl &decl, const std::string &message) {
    throw ParamError(decl.full_name() + ": " + message);
}

std::string_view trim(std::string_view text) {
    const auto first = text.find_first_not_of(" \t\r\n");
    if (first == std::string_view::npos) return {};
    return text.substr(first, text.find_last_not_of(" \t\r\n") - first + 1);
}

std::string names_of(const ParamDecl &decl) {
    std::string list;
    for (const auto &name : decl.enum_names) list += (list.empty() ? "" : ", ") + name;
    return list;
}

std::string range_of(const ParamDecl &decl) { return "[" + format(decl.min) + ", " + format(decl.max) + "]"; }

bool is_vector(atoll_param_type type) {
    return type == ATOLL_PARAM_VEC3 || type == ATOLL_PARAM_COLOR || type == ATOLL_PARAM_DIRECTION;
}

// What is wrong with a value of the declared type, or "" when it is acceptable.
std::string problem(const ParamDecl &decl, const atoll_value &value) {
    const bool ranged = decl.has_range();
    switch (decl.type) {
    case ATOLL_PARAM_FLOAT:
        if (!std::isfinite(value.f)) return format(value.f) + " is not a finite number";
        if (ranged && (value.f < decl.min || value.f > decl.max))
            return format(value.f) + " is outside the range " + range_of(decl);
        return {};
    case ATOLL_PARAM_INT: {
        const auto i = static_cast<double>(value.i);
        if (ranged && (i < decl.min || i > decl.max))
            return std::to_string(value.i) + " is outside the range " + range_of(decl);
        return {};
    }
    case ATOLL_PARAM_BOOL:
        if (value.i != 0 && value.i != 1) return std::to_string(value.i) + " is not 0 (false) or 1 (true)";
        return {};
    case ATOLL_PARAM_ENUM:
        if (value.i < 0 || value.i >= static_cast<int64_t>(decl.enum_names.size()))
            return "index " + std::to_string(value.i) + " is outside 0.." +
                   std::to_string(static_cast<int64_t>(decl.enum_names.size()) - 1) + " (" + names_of(decl) + ")";
        return {};
    case ATOLL_PARAM_VEC3:
    case ATOLL_PARAM_COLOR:
    case ATOLL_PARAM_DIRECTION:
        for (int i = 0; i < 3; ++i) {
            const char component = (decl.type == ATOLL_PARAM_COLOR ? "rgb" : "xyz")[i];
            const std::string which = std::string("component ") + component + " = " + format(value.v[i]);
            if (!std::isfinite(value.v[i])) return which + " is not a finite number";
            if (ranged && (value.v[i] < decl.min || value.v[i] > decl.max))
                return which + " is outside the range " + range_of(decl);
        }
        return {};
    case ATOLL_PARAM_STRING: return {}; // the text is checked by check_string
    default: return "unknown parameter type " + std::to_string(static_cast<uint32_t>(decl.type));
    }
}

[[noreturn]] void not_text(const ParamDecl &decl) {
    fail(decl, "is a string parameter, whose value is text held beside atoll_value; this is a host bug "
               "(it should have used the string functions of params/parameter.hpp)");
}

float to_float(const ParamDecl &decl, double value) {
    if (!std::isfinite(value) || std::abs(value) > FLT_MAX)
        fail(decl, format(value) + " is not a finite 32-bit number");
    return static_cast<float>(value);
}

int64_t integral(const ParamDecl &decl, double value, const std::string &given) {
    if (!std::isfinite(value) || value != std::trunc(value)) fail(decl, given + " is not an integer");
    if (value < kInt64Low || value >= kInt64High) fail(decl, given + " is outside the 64-bit integer range");
    return static_cast<int64_t>(value);
}

int64_t json_integer(const ParamDecl &decl, const Json &value) {
    if (value.is_number_unsigned() && value.get<uint64_t>() > uint64_t(INT64_MAX))
        fail(decl, shown(value) + " is outside the 64-bit integer range");
    if (value.is_number_integer()) return value.get<int64_t>();
    if (value.is_number_float()) return integral(decl, value.get<double>(), shown(value));
    fail(decl, "expected an integer, got " + shown(value));
}

// from_chars reads no '+' sign; people type one. The whole text must be the number.
template <typename T>
std::optional<T> parse_number(const ParamDecl &decl, std::string_view text) {
    std::string_view digits = text;
    if (digits.size() > 1 && digits[0] == '+' && digits[1] != '-' && digits[1] != '+') digits.remove_prefix(1);
    T out{};
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), out);
    if (error == std::errc::result_out_of_range)
        fail(decl,
             quote(text) + " is outside the range of " + (std::is_integral_v<T> ? "a 64-bit integer" : "a double"));
    if (error != std::errc() || end != digits.data() + digits.size()) return {};
    return out;
}

std::optional<int64_t> parse_integer(const ParamDecl &decl, std::string_view text) {
    if (const auto i = parse_number<int64_t>(decl, text)) return i;
    if (const auto d = parse_number<double>(decl, text)) return integral(decl, *d, quote(text));
    return {};
}

std::optional<int64_t> find_enum(const ParamDecl &decl, std::string_view name) {
    const auto it = std::find(decl.enum_names.begin(), decl.enum_names.end(), name);
    if (it != decl.enum_names.end()) return it - decl.enum_names.begin();
    for (const auto &[alias, index] : decl.enum_aliases)
        if (alias == name) return index;
    return {};
}

[[noreturn]] void not_an_enum(const ParamDecl &decl, const std::string &given) {
    fail(decl, given + " is not one of: " + names_of(decl) + " (or an index 0.." +
                   std::to_string(decl.enum_names.size() - 1) + ")");
}

} // namespace

bool valid_name(const std::string &name) {
    if (name.empty() || name.size() > kMaxNameLength || name[0] < 'a' || name[0] > 'z') return false;
    return std::all_of(name.begin(), name.end(),
                       [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'; });
}

ParamDecl copy_declaration(const std::string &plugin, const atoll_param_desc *desc) {
    if (!desc) throw ParamError(plugin + ": parameter descriptor is NULL");
    if (desc->struct_size < kRequiredSize)
        throw ParamError(plugin + ": atoll_param_desc.struct_size is " + std::to_string(desc->struct_size) +
                         ", smaller than the " + std::to_string(kRequiredSize) +
                         " bytes of its required fields (struct_size, name, type, default_value)");
    // ABI rule: a plugin built against an older header leaves the newer fields zero.
    atoll_param_desc d;
    std::memset(&d, 0, sizeof d);
    std::memcpy(&d, desc, std::min<std::size_t>(desc->struct_size, sizeof d));

    if (!d.name) throw ParamError(plugin + ": a parameter descriptor has a NULL name");
    ParamDecl decl;
    decl.plugin = plugin;
    decl.name = d.name;
    if (!valid_name(decl.name))
        throw ParamError(plugin + ": parameter name " + quote(decl.name) + " is invalid; names are 1 to " +
                         std::to_string(kMaxNameLength) + " characters of a-z, 0-9 and _, starting with a letter");
    if (static_cast<uint32_t>(d.type) >= ATOLL_PARAM_TYPE_COUNT)
        fail(decl, "unknown type " + std::to_string(static_cast<uint32_t>(d.type)) + " (this host knows 0.." +
                       std::to_string(ATOLL_PARAM_TYPE_COUNT - 1) + ")");
    decl.type = d.type;
    decl.default_value = d.default_value;
    decl.min = d.min;
    decl.max = d.max;
    decl.step = d.step;
    decl.flags = d.flags;
    decl.label = d.label && *d.label ? d.label : decl.name;
    decl.description = d.description ? d.description : "";

    if (!std::isfinite(d.min) || !std::isfinite(d.max)) fail(decl, "min and max must be finite, got " + range_of(decl));
    if (!std::isfinite(d.step) || d.step < 0) fail(decl, "step must be a finite number >= 0, got " + format(d.step));
    if (decl.has_range() && decl.min > decl.max) fail(decl, "min is greater than max in " + range_of(decl));
    if ((decl.flags & ATOLL_PARAM_LOG_SCALE) && !(decl.min > 0))
        fail(decl, "ATOLL_PARAM_LOG_SCALE needs min > 0, got min " + format(decl.min));
    if (decl.type == ATOLL_PARAM_ENUM) {
        for (const char *const *name = d.enum_names; name && *name; ++name) {
            if (!**name) fail(decl, "enum_names contains an empty name");
            if (std::find(decl.enum_names.begin(), decl.enum_names.end(), *name) != decl.enum_names.end())
                fail(decl, "enum_names contains " + quote(*name) + " twice");
            decl.enum_names.emplace_back(*name);
        }
        if (decl.enum_names.empty())
            fail(decl, "an enum parameter needs at least one name in enum_names (a NULL-terminated "
                       "array)");
        // enum_aliases exists only in descriptors that are long enough.
        const bool has_aliases = desc->struct_size >= offsetof(atoll_param_desc, enum_aliases) + sizeof(const char *);
        for (const char *const *pair = has_aliases ? d.enum_aliases : nullptr; pair && *pair; pair += 2) {
            const std::string alias = pair[0];
            if (!pair[1]) fail(decl, "enum_aliases ends after " + quote(alias) + "; it holds {old name, name} pairs");
            if (find_enum(decl, alias))
                fail(decl, "enum_aliases names " + quote(alias) + ", which is already a name or an alias");
            const auto target = std::find(decl.enum_names.begin(), decl.enum_names.end(), pair[1]);
            if (target == decl.enum_names.end())
                fail(decl, "enum_aliases maps " + quote(alias) + " to " + quote(pair[1]) +
                               ", which is not one of: " + names_of(decl));
            decl.enum_aliases.emplace_back(alias, target - decl.enum_names.begin());
        }
    }
    if (const std::string p = problem(decl, decl.default_value); !p.empty())
        fail(decl, "the declared default is invalid: " + p);
    // aliases exists only in descriptors that are long enough.
    const bool has_aliases = desc->struct_size >= offsetof(atoll_param_desc, aliases) + sizeof(const char *);
    for (const char *const *alias = has_aliases ? d.aliases : nullptr; alias && *alias; ++alias) {
        if (!valid_name(*alias) || *alias == decl.name ||
            std::find(decl.aliases.begin(), decl.aliases.end(), *alias) != decl.aliases.end())
            fail(decl, "aliases holds " + quote(*alias) +
                           ", which is not a valid parameter name or is "
                           "already the name or an alias");
        decl.aliases.emplace_back(*alias);
    }
    if (decl.type == ATOLL_PARAM_STRING) {
        // default_string exists only in descriptors that are long enough (not in v1's).
        const bool has_default = desc->struct_size >= offsetof(atoll_param_desc, default_string) + sizeof(const char *);
        if (has_default && d.default_string) {
            try {
                decl.default_string = check_string(decl, d.default_string);
            } catch (const ParamError &e) {
                fail(decl, std::string("the declared default_string is invalid: ") + e.what());
            }
        }
        if (decl.flags & ATOLL_PARAM_QUALITY_KNOB)
            fail(decl, "a string parameter cannot be a quality knob (atoll sweep sweeps numbers); drop "
                       "ATOLL_PARAM_QUALITY_KNOB");
    }

    if (decl.flags & ATOLL_PARAM_QUALITY_KNOB) {
        decl.reference_value = d.reference_value;
        if (const std::string p = problem(decl, decl.reference_value); !p.empty())
            fail(decl, "the declared reference_value is invalid: " + p);
        if (d.sweep_count > 0 && !d.sweep_values)
            fail(decl, "sweep_count is " + std::to_string(d.sweep_count) + " but sweep_values is NULL");
        if (d.sweep_count > 0) decl.sweep_values.assign(d.sweep_values, d.sweep_values + d.sweep_count);
        for (const double v : decl.sweep_values)
            if (!std::isfinite(v)) fail(decl, "sweep_values contains " + format(v));
    }
    return decl;
}

void check_range(const ParamDecl &decl, const atoll_value &value) {
    if (const std::string p = problem(decl, value); !p.empty()) fail(decl, p);
}

std::string check_string(const ParamDecl &decl, std::string_view text) {
    if (text.size() > kMaxStringLength)
        fail(decl, "the text is " + std::to_string(text.size()) + " bytes, more than the " +
                       std::to_string(kMaxStringLength) + " a string parameter holds");
    for (std::size_t k = 0; k < text.size(); ++k)
        if (static_cast<unsigned char>(text[k]) < 0x20 || text[k] == 0x7f)
            fail(decl, "the text has a control character (code " + std::to_string(static_cast<unsigned char>(text[k])) +
                           ") at byte " + std::to_string(k) + "; a string parameter is one line of printable text");
    return std::string(text);
}

std::string string_from_json(const ParamDecl &decl, const nlohmann::ordered_json &json) {
    if (decl.type != ATOLL_PARAM_STRING) fail(decl, "is not a string parameter");
    if (!json.is_string()) fail(decl, "expected a string, got " + shown(json));
    return check_string(decl, json.get_ref<const std::string &>());
}

atoll_value from_json(const ParamDecl &decl, const nlohmann::ordered_json &json) {
    atoll_value value{};
    switch (decl.type) {
    case ATOLL_PARAM_STRING: not_text(decl);
    case ATOLL_PARAM_FLOAT:
        if (!json.is_number()) fail(decl, "expected a number, got " + shown(json));
        value.f = json.get<double>();
        break;
    case ATOLL_PARAM_INT: value.i = json_integer(decl, json); break;
    case ATOLL_PARAM_BOOL:
        if (!json.is_boolean()) fail(decl, "expected true or false, got " + shown(json));
        value.i = json.get<bool>() ? 1 : 0;
        break;
    case ATOLL_PARAM_ENUM:
        if (json.is_string()) {
            const auto i = find_enum(decl, json.get_ref<const std::string &>());
            if (!i) not_an_enum(decl, shown(json));
            value.i = *i;
        } else if (json.is_number()) value.i = json_integer(decl, json);
        else fail(decl, "expected one of " + names_of(decl) + " (or its index), got " + shown(json));
        break;
    default:
        if (!is_vector(decl.type)) fail(decl, problem(decl, value));
        if (!json.is_array() || json.size() != 3 ||
            !std::all_of(json.begin(), json.end(), [](const Json &c) { return c.is_number(); }))
            fail(decl, "expected an array of 3 numbers [x, y, z], got " + shown(json));
        for (int i = 0; i < 3; ++i) value.v[i] = to_float(decl, json[i].get<double>());
    }
    check_range(decl, value);
    return value;
}

atoll_value from_string(const ParamDecl &decl, std::string_view text) {
    const std::string_view t = trim(text);
    atoll_value value{};
    switch (decl.type) {
    case ATOLL_PARAM_STRING: not_text(decl);
    case ATOLL_PARAM_FLOAT: {
        const auto d = parse_number<double>(decl, t);
        if (!d) fail(decl, quote(text) + " is not a number");
        value.f = *d;
        break;
    }
    case ATOLL_PARAM_INT: {
        const auto i = parse_integer(decl, t);
        if (!i) fail(decl, quote(text) + " is not an integer");
        value.i = *i;
        break;
    }
    case ATOLL_PARAM_BOOL: {
        std::string lower(t);
        std::transform(lower.begin(), lower.end(), lower.begin(),
                       [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        if (lower == "true" || lower == "on" || lower == "1") value.i = 1;
        else if (lower == "false" || lower == "off" || lower == "0") value.i = 0;
        else fail(decl, quote(text) + " is not a boolean; use true/false, on/off or 1/0");
        break;
    }
    case ATOLL_PARAM_ENUM: {
        auto i = find_enum(decl, t);
        if (!i) i = parse_integer(decl, t);
        if (!i) not_an_enum(decl, quote(text));
        value.i = *i;
        break;
    }
    default: {
        if (!is_vector(decl.type)) fail(decl, problem(decl, value));
        std::string_view inner = t;
        if (inner.starts_with('[') && inner.ends_with(']')) inner = inner.substr(1, inner.size() - 2);
        std::vector<std::string_view> parts;
        for (std::size_t start = 0, comma = 0; comma != std::string_view::npos; start = comma + 1) {
            comma = inner.find(',', start);
            parts.push_back(trim(inner.substr(start, comma - start)));
        }
        std::optional<double> d[3];
        for (std::size_t i = 0; i < 3 && parts.size() == 3; ++i) d[i] = parse_number<double>(decl, parts[i]);
        if (!d[0] || !d[1] || !d[2]) fail(decl, quote(text) + " is not a vector; expected x,y,z such as 0.1,0.2,0.3");
        for (int i = 0; i < 3; ++i) value.v[i] = to_float(decl, *d[i]);
    }
    }
    check_range(decl, value);
    return value;
}

nlohmann::ordered_json to_json(const ParamDecl &decl, const atoll_value &value) {
    switch (decl.type) {
    case ATOLL_PARAM_STRING: not_text(decl);
    case ATOLL_PARAM_FLOAT: return value.f;
    case ATOLL_PARAM_INT: return value.i;
    case ATOLL_PARAM_BOOL: return value.i != 0;
    case ATOLL_PARAM_ENUM:
        if (value.i >= 0 && value.i < static_cast<int64_t>(decl.enum_names.size()))
            return decl.enum_names[static_cast<std::size_t>(value.i)];
        return value.i;
    default: return Json::array({widen(value.v[0]), widen(value.v[1]), widen(value.v[2])});
    }
}

std::string to_string(const ParamDecl &decl, const atoll_value &value) {
    switch (decl.type) {
    case ATOLL_PARAM_STRING: not_text(decl);
    case ATOLL_PARAM_FLOAT: return format(value.f);
    case ATOLL_PARAM_INT: return std::to_string(value.i);
    case ATOLL_PARAM_BOOL: return value.i != 0 ? "true" : "false";
    case ATOLL_PARAM_ENUM: {
        const Json json = to_json(decl, value);
        return json.is_string() ? json.get<std::string>() : std::to_string(value.i);
    }
    default: return format(value.v[0]) + "," + format(value.v[1]) + "," + format(value.v[2]);
    }
}

const char *type_name(atoll_param_type type) {
    switch (type) {
    case ATOLL_PARAM_FLOAT: return "float";
    case ATOLL_PARAM_INT: return "int";
    case ATOLL_PARAM_BOOL: return "bool";
    case ATOLL_PARAM_ENUM: return "enum";
    case ATOLL_PARAM_VEC3: return "vec3";
    case ATOLL_PARAM_COLOR: return "color";
    case ATOLL_PARAM_DIRECTION: return "direction";
    case ATOLL_PARAM_STRING: return "string";
    default: return "unknown";
    }
}

namespace {
// Splits "plugin.kind[entity]" (the part before a parameter name); `refuse` builds the error.
template <class Refuse>
EntityReference split_reference(std::string_view text, Refuse &&refuse) {
    const auto open = text.find('['), close = text.rfind(']');
    if (open == std::string_view::npos || close == std::string_view::npos || close < open)
        throw refuse("expected plugin.kind[entity]");
    const std::string_view head = trim(text.substr(0, open));
    const auto dot = head.rfind('.');
    if (dot == std::string_view::npos) throw refuse("no '.' between plugin and entity kind");
    EntityReference r{std::string(trim(head.substr(0, dot))), std::string(trim(head.substr(dot + 1))),
                      std::string(text.substr(open + 1, close - open - 1))};
    if (r.plugin.empty()) throw refuse("the plugin name is empty");
    if (std::string why = plugin::id_violation(r.plugin); !why.empty()) throw refuse(why);
    if (r.kind.empty()) throw refuse("the entity kind is empty");
    if (r.entity.empty()) throw refuse("the entity name between [ and ] is empty");
    return r;
}
} // namespace

Assignment parse_assignment(std::string_view text) {
    auto refuse = [&](const std::string &why) {
        return ParamError("invalid assignment " + quote(text) + ": " + why +
                          "; expected plugin.param=value or plugin.kind[entity].param=value, e.g. sky.exposure=1.5 "
                          "or lighting.spot_light[beach].color=1,0.5,0");
    };
    // Entity names cannot hold '=' (check_entity_name), so the first '=' ends the target.
    const auto equals = text.find('=');
    if (equals == std::string_view::npos) throw refuse("no '='");
    const std::string_view left = trim(text.substr(0, equals));
    Assignment a;
    a.value = std::string(trim(text.substr(equals + 1)));
    if (const auto close = left.rfind(']'); left.find('[') != std::string_view::npos) {
        if (close == std::string_view::npos) throw refuse("'[' without ']'");
        const auto r = split_reference(left.substr(0, close + 1), refuse);
        a.plugin = r.plugin, a.kind = r.kind, a.entity = r.entity;
        const std::string_view after = trim(left.substr(close + 1));
        if (after.size() < 2 || after[0] != '.') throw refuse("expected .param after ]");
        a.param = std::string(trim(after.substr(1)));
    } else {
        const auto dot = left.rfind('.');
        if (dot == std::string_view::npos) throw refuse("no '.' between plugin and parameter name");
        a.plugin = std::string(trim(left.substr(0, dot)));
        a.param = std::string(trim(left.substr(dot + 1)));
    }
    if (a.plugin.empty()) throw refuse("the plugin name is empty");
    if (std::string why = plugin::id_violation(a.plugin); !why.empty()) throw refuse(why);
    if (a.param.empty()) throw refuse("the parameter name is empty");
    if (a.value.empty()) throw refuse("the value is empty");
    return a;
}

EntityReference parse_entity_reference(std::string_view text) {
    auto refuse = [&](const std::string &why) {
        return ParamError("invalid entity " + quote(text) + ": " + why +
                          "; expected plugin.kind[entity], e.g. lighting.spot_light[beach]");
    };
    const auto close = text.rfind(']');
    if (close != std::string_view::npos && !trim(text.substr(close + 1)).empty()) throw refuse("text after ]");
    return split_reference(trim(text), refuse);
}

} // namespace atl::params

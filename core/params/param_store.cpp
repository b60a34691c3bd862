#include "params/param_store.hpp"

#include <algorithm>
#include <atomic>

namespace atl::params {

atoll_param_id Schema::add(const atoll_param_desc *desc) {
    ParamDecl decl = copy_declaration(owner_, desc);
    if (find(decl.name)) throw ParamError("parameter '" + decl.full_name() + "' is declared twice");
    for (const auto &alias : decl.aliases)
        if (find(alias))
            throw ParamError("parameter '" + decl.full_name() + "' has the alias '" + alias +
                             "', which another parameter already answers to");
    decls_.push_back(std::move(decl));
    return static_cast<atoll_param_id>(decls_.size());
}

const ParamDecl *Schema::find(std::string_view name) const {
    for (const auto &d : decls_)
        if (d.name == name || std::find(d.aliases.begin(), d.aliases.end(), name) != d.aliases.end()) return &d;
    return nullptr;
}

size_t Schema::index_of(std::string_view name) const {
    if (const ParamDecl *d = find(name)) return static_cast<size_t>(d - decls_.data());
    std::string known;
    for (const auto &d : decls_) known += (known.empty() ? "" : ", ") + d.name + " (" + type_name(d.type) + ")";
    throw ParamError("'" + owner_ + "' has no parameter '" + std::string(name) +
                     "'; its parameters: " + (known.empty() ? "none" : known));
}

ParamValues ParamValues::defaults(const Schema &schema) {
    ParamValues v;
    for (const auto &d : schema.decls()) {
        v.values.push_back(d.default_value);
        v.texts.push_back(d.type == ATOLL_PARAM_STRING ? d.default_string : std::string());
    }
    return v;
}

void ParamValues::set_json(const Schema &schema, size_t index, const nlohmann::ordered_json &value) {
    const auto &d = schema.decls().at(index);
    if (d.type == ATOLL_PARAM_STRING) texts[index] = string_from_json(d, value);
    else values[index] = from_json(d, value);
}

void ParamValues::set_text(const Schema &schema, size_t index, std::string_view text) {
    const auto &d = schema.decls().at(index);
    if (d.type == ATOLL_PARAM_STRING) texts[index] = check_string(d, text);
    else values[index] = from_string(d, text);
}

void ParamValues::set_value(const Schema &schema, size_t index, const atoll_value &value) {
    const auto &d = schema.decls().at(index);
    if (d.type == ATOLL_PARAM_STRING)
        throw ParamError(d.full_name() + " is a string parameter; set it with set_string_parameter");
    check_range(d, value);
    values[index] = value;
}

void ParamValues::set_string(const Schema &schema, size_t index, std::string_view text) {
    const auto &d = schema.decls().at(index);
    if (d.type != ATOLL_PARAM_STRING)
        throw ParamError(d.full_name() + " is a " + type_name(d.type) +
                         " parameter, not a string; set it with set_parameter");
    texts[index] = check_string(d, text);
}

nlohmann::ordered_json ParamValues::json(const Schema &schema, size_t index) const {
    const auto &d = schema.decls().at(index);
    if (d.type == ATOLL_PARAM_STRING) return texts[index];
    return to_json(d, values[index]);
}

uint64_t next_generation() {
    static std::atomic<uint64_t> counter{1};
    return ++counter;
}

namespace {
// Length of the UTF-8 sequence starting at text[k], 0 when it is not a well-formed one
// (overlong forms, surrogates and code points past U+10FFFF included).
size_t utf8_sequence(const std::string &text, size_t k) {
    const auto byte = [&](size_t i) { return static_cast<unsigned char>(text[i]); };
    const unsigned char c = byte(k);
    if (c < 0x80) return 1;
    size_t n = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC2 ? 2 : 0;
    if (n == 0 || c > 0xF4 || k + n > text.size()) return 0;
    for (size_t i = 1; i < n; ++i)
        if ((byte(k + i) & 0xC0) != 0x80) return 0;
    const unsigned char c1 = byte(k + 1);
    if ((c == 0xE0 && c1 < 0xA0) || (c == 0xED && c1 >= 0xA0) || (c == 0xF0 && c1 < 0x90) || (c == 0xF4 && c1 >= 0x90))
        return 0;
    return n;
}
} // namespace

void check_entity_name(const std::string &kind, const std::string &name) {
    auto refuse = [&](const std::string &why) {
        throw ParamError(kind + ": entity name " +
                         nlohmann::ordered_json(name).dump(-1, ' ', true, nlohmann::json::error_handler_t::replace) +
                         " " + why + "; names are 1 to 64 bytes of UTF-8 without control characters, '[', ']' or '='");
    };
    if (name.empty()) refuse("is empty");
    if (name.size() > 64) refuse("is longer than 64 bytes");
    for (size_t k = 0; k < name.size();) {
        const size_t n = utf8_sequence(name, k);
        if (n == 0) refuse("is not valid UTF-8");
        const unsigned char c = static_cast<unsigned char>(name[k]);
        if (n == 1 && (c < 0x20 || c == 0x7F)) refuse("contains a control character");
        if (c == '[' || c == ']' || c == '=') refuse("contains '" + std::string(1, char(c)) + "'");
        k += n;
    }
}

EntityKind::EntityKind(std::string plugin, std::string name, uint32_t max_count, std::string label,
                       std::string description)
    : plugin_(std::move(plugin)), name_(std::move(name)), label_(std::move(label)),
      description_(std::move(description)), max_count_(max_count), schema_(plugin_ + "." + name_),
      generation_(next_generation()) {}

void EntityKind::touch() { generation_ = next_generation(); }

Entity *EntityKind::find_if_any(const std::string &name) {
    for (auto &e : entities_)
        if (e.name == name) return &e;
    return nullptr;
}

Entity &EntityKind::find(const std::string &name) {
    if (Entity *e = find_if_any(name)) return *e;
    std::string names;
    for (const auto &e : entities_) names += (names.empty() ? "" : ", ") + e.name;
    throw ParamError(full_name() + " has no entity named '" + name +
                     "'; its entities: " + (names.empty() ? "none" : names));
}

const Entity &EntityKind::find(const std::string &name) const { return const_cast<EntityKind *>(this)->find(name); }

void EntityKind::check_new_name(const std::string &name) const {
    check_entity_name(full_name(), name);
    for (const auto &e : entities_)
        if (e.name == name)
            throw ParamError(full_name() + ": an entity named '" + name +
                             "' already exists; names are unique within a kind");
}

Entity &EntityKind::add(const std::string &name) {
    check_new_name(name);
    if (entities_.size() >= max_count_)
        throw ParamError(full_name() + ": cannot add '" + name + "': the kind holds at most " +
                         std::to_string(max_count_) + " entities");
    static std::atomic<uint64_t> ids{0};
    entities_.push_back({++ids, name, "", ParamValues::defaults(schema_)});
    touch();
    return entities_.back();
}

Entity &EntityKind::duplicate(const std::string &name, const std::string &copy_name) {
    const ParamValues values = find(name).values;
    Entity &copy = add(copy_name);
    copy.values = values;
    return copy;
}

void EntityKind::remove(const std::string &name) {
    const Entity &e = find(name);
    entities_.erase(entities_.begin() + (&e - entities_.data()));
    touch();
}

void EntityKind::rename(const std::string &name, const std::string &new_name) {
    Entity &e = find(name);
    if (name == new_name) return;
    check_new_name(new_name);
    e.name = new_name;
    touch();
}

void EntityKind::set_json(const std::string &entity, std::string_view param, const nlohmann::ordered_json &value) {
    find(entity).values.set_json(schema_, schema_.index_of(param), value);
    touch();
}

void EntityKind::set_text(const std::string &entity, std::string_view param, std::string_view text) {
    find(entity).values.set_text(schema_, schema_.index_of(param), text);
    touch();
}

void EntityKind::clear() {
    entities_.clear();
    touch();
}

} // namespace atl::params

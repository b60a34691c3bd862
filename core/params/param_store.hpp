// Where parameter values live: a schema (the declarations a plugin or one of its entity kinds
// made) and the values of one holder (the plugin itself, or one entity). Every way of setting
// a value (scene file, --set, the viewer, the C API) goes through ParamValues::set_*, which
// validates against the declaration first.
#pragma once

#include "params/parameter.hpp"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace atl::params {

class Schema {
public:
    // `owner` prefixes names in messages: "sky", or "lighting.spot_light" for an entity kind.
    explicit Schema(std::string owner = {}) : owner_(std::move(owner)) {}
    // Copies and checks the plugin's descriptor; ParamError for a bad or duplicate one.
    // Returns the id the plugin uses (1-based index).
    atoll_param_id add(const atoll_param_desc *desc);
    const std::vector<ParamDecl> &decls() const { return decls_; }
    size_t size() const { return decls_.size(); }
    // Index of the parameter, or ParamError listing the parameters that exist.
    size_t index_of(std::string_view name) const;
    const ParamDecl *find(std::string_view name) const;
    const std::string &owner() const { return owner_; }

private:
    std::string owner_;
    std::vector<ParamDecl> decls_;
};

// Values for every declaration of one schema, index for index. STRING parameters keep their
// text in `texts` (atoll_value has a frozen size); other types in `values`.
struct ParamValues {
    std::vector<atoll_value> values;
    std::vector<std::string> texts;

    static ParamValues defaults(const Schema &schema);
    // Each validates and throws ParamError naming the parameter; the value is unchanged then.
    void set_json(const Schema &schema, size_t index, const nlohmann::ordered_json &value);
    void set_text(const Schema &schema, size_t index, std::string_view text); // --set syntax
    void set_value(const Schema &schema, size_t index, const atoll_value &value);
    void set_string(const Schema &schema, size_t index, std::string_view text);
    nlohmann::ordered_json json(const Schema &schema, size_t index) const;
};

// One instance of an entity kind.
struct Entity {
    uint64_t id = 0;         // stable across renames and reordering, never reused in a process
    std::string name;        // unique within its kind
    std::string loaded_name; // its name in the scene file it came from ("" when added later)
    ParamValues values;
};

// An entity kind a plugin declared, and its instances in scene order.
class EntityKind {
public:
    EntityKind(std::string plugin, std::string name, uint32_t max_count, std::string label, std::string description);
    const std::string &name() const { return name_; }
    const std::string &label() const { return label_; }
    const std::string &description() const { return description_; }
    uint32_t max_count() const { return max_count_; }
    Schema &schema() { return schema_; }
    const Schema &schema() const { return schema_; }
    const std::vector<Entity> &entities() const { return entities_; }
    std::vector<Entity> &entities_mutable() { return entities_; } // values and ids only; then touch()
    uint64_t generation() const { return generation_; }
    std::string full_name() const { return schema_.owner(); } // "lighting.spot_light"

    // Every change below validates first (ParamError naming the kind, the entity and what
    // exists) and moves the generation on.
    Entity &add(const std::string &name); // at its defaults, at the end
    Entity &duplicate(const std::string &name, const std::string &copy_name);
    void remove(const std::string &name);
    void rename(const std::string &name, const std::string &new_name);
    void clear();
    Entity &find(const std::string &name); // ParamError listing the names
    const Entity &find(const std::string &name) const;
    Entity *find_if_any(const std::string &name);
    // One parameter of one entity, validated as ParamValues::set_json/set_text do.
    void set_json(const std::string &entity, std::string_view param, const nlohmann::ordered_json &value);
    void set_text(const std::string &entity, std::string_view param, std::string_view text);
    // After changes through entities_mutable().
    void touch();

private:
    void check_new_name(const std::string &name) const;

    std::string plugin_, name_, label_, description_;
    uint32_t max_count_;
    Schema schema_;
    std::vector<Entity> entities_;
    uint64_t generation_;
};

// An entity's name: 1 to 64 bytes of valid UTF-8 without control characters or the
// characters the --set syntax uses ('[', ']', '='). ParamError saying what is wrong.
void check_entity_name(const std::string &kind, const std::string &name);

// A value that changes on every call, process-wide: generations never return to an old value.
uint64_t next_generation();

} // namespace atl::params

// Header-only C++17 wrapper over the Atoll C ABI (plugin.h).
//
// A plugin derives from atl::Plugin, registers what it offers in init(), and ends its source
// with ATOLL_PLUGIN(Class). Every call from the host into the plugin goes through a trampoline
// that catches every exception and turns it into an error status plus a log line, so no C++
// exception ever crosses the library boundary. Closures live in the plugin; the host only sees
// C function pointers and `user` pointers.
#ifndef ATOLL_PLUGIN_HPP
#define ATOLL_PLUGIN_HPP

#include "atoll/plugin.h"

#include <array>
#include <cstddef>
#include <cstring>
#include <exception>
#include <functional>
#include <initializer_list>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace atl {

// The C ABI's handle of one loaded plugin (atoll_host): the host's record of this plugin, which
// every suite call takes. Not the host itself; Host below is the facade over one (Host::raw()).
using PluginHandle = atoll_host;

// Thrown by the wrapper (and by plugins) to fail an init or a pass with a message.
class Error : public std::runtime_error {
public:
    explicit Error(const std::string &what, atoll_status status = ATOLL_ERROR)
        : std::runtime_error(what), status_(status) {}
    atoll_status status() const noexcept { return status_; }

private:
    atoll_status status_;
};

// Static description of a plugin; strings must outlive the library (literals do).
struct PluginInfo {
    const char *id;
    const char *name;
    uint32_t major, minor, patch;
    const char *description = nullptr;
    std::vector<const char *> depends = {};
    std::vector<const char *> provides = {};
};

struct Param {
    atoll_param_id id = 0;
};

struct EntityKind {
    atoll_entity_kind id = 0;
};

// Zero-initialised descriptor of the given type with its struct_size set.
template <class T>
T desc() {
    T d;
    std::memset(&d, 0, sizeof d);
    d.struct_size = static_cast<uint32_t>(sizeof d);
    return d;
}

// Parameter descriptors, for Host::add_parameter and Host::add_entity_parameter; set further
// fields (step, label, sweep values...) on the result before adding it.
inline atoll_param_desc float_param(const char *name, double def, double min, double max,
                                    const char *description = nullptr, uint32_t flags = 0) {
    auto d = desc<atoll_param_desc>();
    d.name = name;
    d.type = ATOLL_PARAM_FLOAT;
    d.default_value.f = def;
    d.min = min;
    d.max = max;
    d.flags = flags;
    d.description = description;
    return d;
}
inline atoll_param_desc int_param(const char *name, int64_t def, int64_t min, int64_t max,
                                  const char *description = nullptr, uint32_t flags = 0) {
    auto d = float_param(name, 0.0, static_cast<double>(min), static_cast<double>(max), description, flags);
    d.type = ATOLL_PARAM_INT;
    d.default_value.i = def;
    return d;
}
inline atoll_param_desc bool_param(const char *name, bool def, const char *description = nullptr) {
    auto d = float_param(name, 0.0, 0.0, 0.0, description);
    d.type = ATOLL_PARAM_BOOL;
    d.default_value.i = def ? 1 : 0;
    return d;
}
inline atoll_param_desc vec3_param(const char *name, atoll_param_type type, std::array<float, 3> def, double min = 0,
                                   double max = 0, const char *description = nullptr, uint32_t flags = 0) {
    auto d = float_param(name, 0.0, min, max, description, flags);
    d.type = type;
    for (int k = 0; k < 3; ++k) d.default_value.v[k] = def[k];
    return d;
}
// A STRING parameter (atoll.params v2): text such as a file name.
inline atoll_param_desc string_param(const char *name, const char *def, const char *description = nullptr) {
    auto d = float_param(name, 0.0, 0.0, 0.0, description);
    d.type = ATOLL_PARAM_STRING;
    d.default_string = def;
    return d;
}
// `aliases`: {old name, name, ..., nullptr} (atoll_param_desc::enum_aliases), so scene files
// written before a value was renamed keep loading.
inline atoll_param_desc enum_param(const char *name, const char *const *names, int64_t def,
                                   const char *description = nullptr, const char *const *aliases = nullptr) {
    auto d = float_param(name, 0.0, 0.0, 0.0, description);
    d.type = ATOLL_PARAM_ENUM;
    d.enum_names = names;
    d.default_value.i = def;
    d.enum_aliases = aliases;
    return d;
}

// `d` keeps answering to its former names (atoll_param_desc::aliases, a static NULL-terminated
// array), so scene files written before a rename keep loading.
inline atoll_param_desc renamed_from(atoll_param_desc d, const char *const *aliases) {
    d.aliases = aliases;
    return d;
}

// Makes `d` a quality knob: `atoll sweep` measures each of the `sweep` settings (a static
// array, read when the parameter is added) against `reference`, which is stored as the
// parameter's type holds it (a float's .f, an int's, enum's or bool's .i).
template <size_t N>
atoll_param_desc quality_knob(atoll_param_desc d, double reference, const double (&sweep)[N]) {
    d.flags |= ATOLL_PARAM_QUALITY_KNOB;
    if (d.type == ATOLL_PARAM_FLOAT) d.reference_value.f = reference;
    else d.reference_value.i = static_cast<int64_t>(reference);
    d.sweep_values = sweep;
    d.sweep_count = static_cast<uint32_t>(N);
    return d;
}

namespace detail {
// Typed reads over a class's get(Param) -> atoll_value, shared by the plugin's own parameters
// (Host) and an entity's (Entity).
template <class Self>
class Getters {
public:
    double get_float(Param p) const { return self().get(p).f; }
    int64_t get_int(Param p) const { return self().get(p).i; }
    bool get_bool(Param p) const { return self().get(p).i != 0; }
    std::array<float, 3> get_vec3(Param p) const {
        const auto v = self().get(p);
        return {v.v[0], v.v[1], v.v[2]};
    }

private:
    const Self &self() const { return static_cast<const Self &>(*this); }
};

// Runs f, converting any exception to a status and logging it through `log`.
template <class Log, class F>
atoll_status guarded(Log &&log, const char *where, F &&f) noexcept {
    try {
        f();
        return ATOLL_OK;
    } catch (const Error &e) {
        log(std::string(where) + ": " + e.what());
        return e.status();
    } catch (const std::exception &e) {
        log(std::string(where) + ": unexpected exception: " + e.what());
    } catch (...) {
        log(std::string(where) + ": unexpected non-standard exception");
    }
    return ATOLL_ERROR;
}

// Keeps a list of strings alive and exposes it as a NULL-terminated array.
class CStringList {
public:
    CStringList() = default;
    CStringList(std::initializer_list<std::string> items) : strings_(items) {}
    CStringList(const std::vector<std::string> &items) : strings_(items) {}
    const char *const *get() {
        pointers_.clear();
        for (const auto &s : strings_) pointers_.push_back(s.c_str());
        pointers_.push_back(nullptr);
        return pointers_.data();
    }
    bool empty() const { return strings_.empty(); }

private:
    std::vector<std::string> strings_;
    std::vector<const char *> pointers_;
};
} // namespace detail

// What a pass's callback receives: the C context plus convenience accessors.
class PassContext {
public:
    explicit PassContext(const atoll_pass_context *c) : c_(c) {}
    const atoll_pass_context &raw() const { return *c_; }
    double time() const { return c_->time; }
    uint64_t frame() const { return c_->frame; }
    uint32_t width() const { return c_->width; }
    uint32_t height() const { return c_->height; }
    const atoll_camera &camera() const { return *c_->camera; }
    uint32_t framebuffer() const { return c_->framebuffer; }
    // Which run of an instanced pass this is (PassSpec::instance_count); 0 on older hosts.
    uint32_t instance() const {
        return c_->struct_size >= offsetof(atoll_pass_context, instance) + sizeof(c_->instance) ? c_->instance : 0;
    }
    uint32_t texture(const char *resource) const { return c_->services->texture(c_, resource); }
    // 0 on a host older than the buffer service, like an absent resource.
    uint32_t buffer(const char *resource) const {
        const auto *s = c_->services;
        return s->struct_size >= offsetof(atoll_pass_services, buffer) + sizeof(s->buffer) && s->buffer
                   ? s->buffer(c_, resource)
                   : 0;
    }
    void draw_drawables(uint32_t phase, const atoll_camera &cam) const {
        c_->services->draw_drawables(c_, phase, &cam);
    }
    // Whether the host can draw a part of the drawables (draw_drawables_selected and
    // drawables_generation_selected); older hosts cannot.
    bool selects_drawables() const {
        const auto *s = c_->services;
        return s->struct_size >= offsetof(atoll_pass_services, drawables_generation_selected) + sizeof(void *) &&
               s->draw_drawables_selected && s->drawables_generation_selected;
    }
    // Only with selects_drawables(); `selection` is atoll_drawable_selection bits.
    void draw_drawables(uint32_t phase, const atoll_camera &cam, uint32_t selection) const {
        c_->services->draw_drawables_selected(c_, phase, &cam, selection);
    }
    uint64_t drawables_generation(uint32_t phase, uint32_t selection) const {
        return c_->services->drawables_generation_selected(c_, phase, selection);
    }

private:
    const atoll_pass_context *c_;
};

struct PassSpec {
    std::string name;
    std::vector<std::string> reads;
    std::vector<std::string> writes;
    uint32_t flags = 0;
    int32_t order = 0;
    std::vector<std::string> optional_reads = {};
    // Optional, as the atoll_pass_desc fields of the same names. An exception thrown by one of
    // them is logged; depends_hash then answers 0 (the pass runs), the others "off".
    std::function<uint64_t(const PassContext &)> depends_hash = {};
    std::function<bool()> enabled = {};
    std::function<uint32_t()> instance_count = {};
    std::function<std::string(uint32_t)> instance_name = {};
};

struct ResourceSpec {
    std::string name;
    atoll_format format = ATOLL_FORMAT_RGBA16F;
    float scale = 1.0f;
    uint32_t width = 0, height = 0;
    uint32_t flags = 0;
    uint32_t layers = 0; // >= 1: a 2D array texture
    // Optional: the size now (width, height, layers; a buffer: bytes), asked before each frame;
    // false keeps the declared size, an exception fails the frame. See atoll_resource_desc.get_size.
    std::function<bool(std::array<uint32_t, 3> &)> size = {};
};

class Host;

// One entity as a plugin reads it during a frame (see Host::entities).
class Entity : public detail::Getters<Entity> {
public:
    uint64_t id() const { return id_; }
    const std::string &name() const { return name_; }
    uint32_t index() const { return index_; }
    atoll_value get(Param p) const;
    std::string get_string(Param p) const;

private:
    friend class Host;
    Entity(const Host *host, EntityKind kind, uint32_t index, uint64_t id, std::string name)
        : host_(host), kind_(kind), index_(index), id_(id), name_(std::move(name)) {}
    const Host *host_;
    EntityKind kind_;
    uint32_t index_;
    uint64_t id_;
    std::string name_;
};

// Pixels lent by the host's image service; released when this is destroyed.
class Image {
public:
    Image(Image &&o) noexcept : host_(o.host_), suite_(o.suite_), raw_(o.raw_) { o.suite_ = nullptr; }
    Image(const Image &) = delete;
    Image &operator=(const Image &) = delete;
    Image &operator=(Image &&) = delete;
    ~Image() {
        if (suite_) suite_->release(host_, &raw_);
    }
    const atoll_image &raw() const { return raw_; }
    uint32_t width() const { return raw_.width; }
    uint32_t height() const { return raw_.height; }
    uint32_t channels() const { return raw_.channels; }
    const float *pixels() const { return raw_.pixels; }

private:
    friend class Host;
    Image(atoll_host *host, const atoll_images_suite_v1 *suite) : host_(host), suite_(suite) {
        std::memset(&raw_, 0, sizeof raw_);
        raw_.struct_size = sizeof raw_;
    }
    atoll_host *host_;
    const atoll_images_suite_v1 *suite_;
    atoll_image raw_;
};

// The host as a plugin sees it: suites fetched once, registration helpers.
class Host : public detail::Getters<Host> {
public:
    Host(atoll_host *host, atoll_get_suite_fn get_suite) : host_(host) {
        core_ = static_cast<const atoll_core_suite_v1 *>(get_suite(ATOLL_SUITE_CORE, ATOLL_SUITE_CORE_VERSION));
        // v2 adds entity kinds; a v1 host still runs every plugin that declares none.
        registry_v2_ = static_cast<const atoll_registry_suite_v2 *>(get_suite(ATOLL_SUITE_REGISTRY, 2));
        registry_ = registry_v2_ ? reinterpret_cast<const atoll_registry_suite_v1 *>(registry_v2_)
                                 : static_cast<const atoll_registry_suite_v1 *>(get_suite(ATOLL_SUITE_REGISTRY, 1));
        entities_ =
            static_cast<const atoll_entities_suite_v1 *>(get_suite(ATOLL_SUITE_ENTITIES, ATOLL_SUITE_ENTITIES_VERSION));
        // v2 adds STRING parameters; a v1 host still runs every plugin that declares none.
        params_v2_ = static_cast<const atoll_params_suite_v2 *>(get_suite(ATOLL_SUITE_PARAMS, 2));
        params_ = params_v2_ ? reinterpret_cast<const atoll_params_suite_v1 *>(params_v2_)
                             : static_cast<const atoll_params_suite_v1 *>(get_suite(ATOLL_SUITE_PARAMS, 1));
        shaders_ =
            static_cast<const atoll_shaders_suite_v1 *>(get_suite(ATOLL_SUITE_SHADERS, ATOLL_SUITE_SHADERS_VERSION));
        // Optional: older hosts lack it, and only plugins that read images need it; v2 adds
        // decoding from memory.
        images_v2_ = static_cast<const atoll_images_suite_v2 *>(get_suite(ATOLL_SUITE_IMAGES, 2));
        images_ = images_v2_ ? reinterpret_cast<const atoll_images_suite_v1 *>(images_v2_)
                             : static_cast<const atoll_images_suite_v1 *>(get_suite(ATOLL_SUITE_IMAGES, 1));
        // Optional too: only plugins that read whole files (models) need it.
        files_ = static_cast<const atoll_files_suite_v1 *>(get_suite(ATOLL_SUITE_FILES, 1));
        if (!core_ || !registry_ || !params_ || !shaders_)
            throw Error("the host lacks a suite this plugin needs (atoll.core, atoll.registry, "
                        "atoll.params or atoll.shaders at version 1)",
                        ATOLL_ERROR_UNSUPPORTED);
    }
    Host(const Host &) = delete;
    Host &operator=(const Host &) = delete;

    atoll_host *raw() const { return host_; }
    void log(atoll_log_level level, const std::string &message) const { core_->log(host_, level, message.c_str()); }
    void info(const std::string &m) const { log(ATOLL_LOG_INFO, m); }
    void warn(const std::string &m) const { log(ATOLL_LOG_WARNING, m); }
    void error(const std::string &m) const { log(ATOLL_LOG_ERROR, m); }
    atoll_proc (*gl_loader() const)(const char *) { return core_->gl_get_proc_address; }
    std::string resource_dir() const { return core_->resource_dir(host_); }

    Param add_parameter(const atoll_param_desc &d) {
        Param p;
        check(registry_->add_parameter(host_, &d, &p.id), "add_parameter", d.name);
        return p;
    }
    Param add_float(const char *name, double def, double min, double max, const char *description = nullptr,
                    uint32_t flags = 0) {
        return add_parameter(float_param(name, def, min, max, description, flags));
    }
    Param add_int(const char *name, int64_t def, int64_t min, int64_t max, const char *description = nullptr,
                  uint32_t flags = 0) {
        return add_parameter(int_param(name, def, min, max, description, flags));
    }
    Param add_bool(const char *name, bool def, const char *description = nullptr) {
        return add_parameter(bool_param(name, def, description));
    }
    Param add_vec3(const char *name, atoll_param_type type, std::array<float, 3> def, double min = 0, double max = 0,
                   const char *description = nullptr, uint32_t flags = 0) {
        return add_parameter(vec3_param(name, type, def, min, max, description, flags));
    }

    // Entities (see ATOLL_SUITE_ENTITIES); throw atl::Error on a host without them.
    EntityKind add_entity_kind(const char *name, uint32_t max_count = 0, const char *description = nullptr,
                               const char *label = nullptr) {
        require_entities("add_entity_kind", name);
        auto d = desc<atoll_entity_kind_desc>();
        d.name = name;
        d.max_count = max_count;
        d.description = description;
        d.label = label;
        EntityKind kind;
        check(registry_v2_->add_entity_kind(host_, &d, &kind.id), "add_entity_kind", name);
        return kind;
    }
    Param add_entity_parameter(EntityKind kind, const atoll_param_desc &d) {
        require_entities("add_entity_parameter", d.name);
        Param p;
        check(registry_v2_->add_entity_parameter(host_, kind.id, &d, &p.id), "add_entity_parameter", d.name);
        return p;
    }
    // The kind's entities now, in scene order. Cheap enough per frame; cache what is derived
    // from them on entities_generation.
    std::vector<Entity> entities(EntityKind kind) const {
        require_entities("entities", nullptr);
        std::vector<Entity> out;
        const uint32_t n = entities_->count(host_, kind.id);
        for (uint32_t k = 0; k < n; ++k) {
            auto info = desc<atoll_entity_info>();
            check(entities_->info(host_, kind.id, k, &info), "entity info", nullptr);
            out.push_back(Entity(this, kind, k, info.id, info.name ? info.name : ""));
        }
        return out;
    }
    uint64_t entities_generation(EntityKind kind) const {
        require_entities("entities_generation", nullptr);
        return entities_->generation(host_, kind.id);
    }
    atoll_value entity_value(EntityKind kind, uint32_t index, Param p) const {
        atoll_value v{};
        check(entities_->get(host_, kind.id, index, p.id, &v), "entity parameter", nullptr);
        return v;
    }
    std::string entity_string(EntityKind kind, uint32_t index, Param p) const {
        const char *text = nullptr;
        check(entities_->get_string(host_, kind.id, index, p.id, &text), "entity string parameter", nullptr);
        return text ? text : "";
    }

    // A STRING parameter; throws atl::Error on a host without atoll.params v2.
    Param add_string(const char *name, const char *def, const char *description = nullptr) {
        require_strings("add_string", name);
        return add_parameter(string_param(name, def, description));
    }
    std::string get_string(Param p) const {
        require_strings("get_string", nullptr);
        const char *text = nullptr;
        check(params_v2_->get_string(host_, p.id, &text), "get_string", nullptr);
        return text ? text : "";
    }
    void set_string(Param p, const std::string &value) {
        require_strings("set_string", nullptr);
        check(params_v2_->set_string(host_, p.id, value.c_str()), "set_string", nullptr);
    }

    atoll_value get(Param p) const {
        atoll_value v{};
        check(params_->get(host_, p.id, &v), "get parameter", nullptr);
        return v;
    }
    uint64_t params_generation() const { return params_->generation(host_); }

    void add_resource(const char *name, atoll_format format, float scale = 1.0f, uint32_t width = 0,
                      uint32_t height = 0, uint32_t flags = 0) {
        auto d = desc<atoll_resource_desc>();
        d.name = name;
        d.format = format;
        d.scale = scale;
        d.width = width;
        d.height = height;
        d.flags = flags;
        check(registry_->add_resource(host_, &d), "add_resource", name);
    }
    void add_resource(const ResourceSpec &spec) {
        auto entry = std::make_unique<ResourceEntry>();
        entry->self = this;
        entry->name = spec.name;
        entry->size = spec.size;
        auto d = desc<atoll_resource_desc>();
        d.name = spec.name.c_str();
        d.format = spec.format;
        d.scale = spec.scale;
        d.width = spec.width;
        d.height = spec.height;
        d.flags = spec.flags;
        d.layers = spec.layers;
        if (entry->size) {
            d.user = entry.get();
            d.get_size = [](void *user, uint32_t size[3]) -> uint32_t {
                auto *e = static_cast<ResourceEntry *>(user);
                uint32_t answer = 0;
                const atoll_status s = guard(e, e->name, [&] {
                    std::array<uint32_t, 3> s3{};
                    if (e->size(s3)) {
                        for (int k = 0; k < 3; ++k) size[k] = s3[k];
                        answer = 1;
                    }
                });
                return s == ATOLL_OK ? answer : ATOLL_SIZE_FAILED; // the log says why
            };
        }
        check(registry_->add_resource(host_, &d), "add_resource", spec.name.c_str());
        resources_.push_back(std::move(entry));
    }

    using PassFn = std::function<void(const PassContext &)>;
    void add_pass(const PassSpec &spec, PassFn fn) {
        auto entry = std::make_unique<PassEntry>();
        entry->self = this;
        entry->name = spec.name;
        entry->fn = std::move(fn);
        entry->spec = spec;
        detail::CStringList reads(spec.reads), writes(spec.writes), optional(spec.optional_reads);
        auto d = desc<atoll_pass_desc>();
        d.name = spec.name.c_str();
        d.reads = reads.get();
        d.writes = writes.get();
        d.optional_reads = optional.get();
        d.flags = spec.flags;
        d.order = spec.order;
        d.user = entry.get();
        d.execute = [](void *user, const atoll_pass_context *ctx) -> atoll_status {
            auto *e = static_cast<PassEntry *>(user);
            return guard(e, e->name, [&] { e->fn(PassContext(ctx)); });
        };
        if (spec.depends_hash)
            d.depends_hash = [](void *user, const atoll_pass_context *ctx) -> uint64_t {
                auto *e = static_cast<PassEntry *>(user);
                // Unknown inputs: 0 differs from a successful run's hash, so the pass re-renders.
                return guarded_value(e, uint64_t(0), [&] { return e->spec.depends_hash(PassContext(ctx)); });
            };
        if (spec.enabled)
            d.enabled = [](void *user) -> uint32_t {
                auto *e = static_cast<PassEntry *>(user);
                return guarded_value(e, false, [&] { return e->spec.enabled(); }) ? 1u : 0u;
            };
        if (spec.instance_count)
            d.instance_count = [](void *user) -> uint32_t {
                auto *e = static_cast<PassEntry *>(user);
                return guarded_value(e, uint32_t(0), [&] { return e->spec.instance_count(); });
            };
        if (spec.instance_name)
            d.instance_name = [](void *user, uint32_t instance) -> const char * {
                auto *e = static_cast<PassEntry *>(user);
                return guarded_value(e, static_cast<const char *>(nullptr), [&] {
                    e->label = e->spec.instance_name(instance);
                    return e->label.c_str();
                });
            };
        check(registry_->add_pass(host_, &d), "add_pass", spec.name.c_str());
        passes_.push_back(std::move(entry));
    }

    using DrawFn = std::function<void(const atoll_draw_context &)>;
    /* The box of what the drawable draws now; false when it draws nothing (see get_bounds). */
    using BoundsFn = std::function<bool(const atoll_draw_context &, std::array<float, 3> &bounds_min,
                                        std::array<float, 3> &bounds_max)>;
    void add_drawable(const std::string &name, uint32_t phases, DrawFn fn, std::array<float, 3> bounds_min = {},
                      std::array<float, 3> bounds_max = {}, uint32_t flags = 0, BoundsFn bounds = {}) {
        auto entry = std::make_unique<DrawEntry>();
        entry->self = this;
        entry->name = name;
        entry->fn = std::move(fn);
        entry->bounds = std::move(bounds);
        auto d = desc<atoll_drawable_desc>();
        d.name = name.c_str();
        d.phases = phases;
        d.flags = flags;
        d.user = entry.get();
        if (entry->bounds)
            d.get_bounds = [](void *user, const atoll_draw_context *ctx, float mn[3], float mx[3]) -> uint32_t {
                auto *e = static_cast<DrawEntry *>(user);
                try {
                    std::array<float, 3> a{}, b{};
                    if (!e->bounds(*ctx, a, b)) return 0u;
                    for (int k = 0; k < 3; ++k) mn[k] = a[k], mx[k] = b[k];
                    return 1u;
                } catch (const std::exception &x) {
                    // Nothing may cross the C boundary; an inverted box tells the host "unusable".
                    e->self->error(e->name + ": bounds: " + x.what());
                    for (int k = 0; k < 3; ++k) mn[k] = 1.0f, mx[k] = -1.0f;
                    return 1u;
                } catch (...) {
                    e->self->error(e->name + ": bounds: unknown exception");
                    for (int k = 0; k < 3; ++k) mn[k] = 1.0f, mx[k] = -1.0f;
                    return 1u;
                }
            };
        for (int k = 0; k < 3; ++k) {
            d.bounds_min[k] = bounds_min[k];
            d.bounds_max[k] = bounds_max[k];
        }
        d.draw = [](void *user, const atoll_draw_context *ctx) -> atoll_status {
            auto *e = static_cast<DrawEntry *>(user);
            return guard(e, e->name, [&] { e->fn(*ctx); });
        };
        check(registry_->add_drawable(host_, &d), "add_drawable", name.c_str());
        drawables_.push_back(std::move(entry));
    }

    using PanelFn = std::function<void(const atoll_widgets &)>;
    void add_panel(const std::string &title, PanelFn fn) {
        auto entry = std::make_unique<PanelEntry>();
        entry->self = this;
        entry->title = title;
        entry->fn = std::move(fn);
        auto d = desc<atoll_panel_desc>();
        d.title = title.c_str();
        d.user = entry.get();
        d.draw = [](void *user, const atoll_widgets *w) {
            auto *e = static_cast<PanelEntry *>(user);
            guard(e, e->title, [&] { e->fn(*w); });
        };
        check(registry_->add_panel(host_, &d), "add_panel", title.c_str());
        panels_.push_back(std::move(entry));
    }

    // Builds a program from the plugin's shader files; throws with the host's message logged.
    uint32_t build_program(std::initializer_list<std::pair<atoll_shader_stage, const char *>> stages,
                           const std::string &defines = {}) {
        std::vector<atoll_shader_source> sources;
        for (const auto &[stage, path] : stages) {
            auto s = desc<atoll_shader_source>();
            s.stage = stage;
            s.path = path;
            s.defines = defines.empty() ? nullptr : defines.c_str();
            sources.push_back(s);
        }
        uint32_t program = 0;
        if (shaders_->build_program(host_, sources.data(), static_cast<uint32_t>(sources.size()), &program) != ATOLL_OK)
            throw Error("shader program failed to build (errors above)");
        return program;
    }

    // Loads an image through the host (paths as documented at ATOLL_SUITE_IMAGES); throws
    // atl::Error with the host's message. The pixels stay valid while the Image lives.
    Image load_image(const std::string &path, uint32_t channel = ATOLL_IMAGE_ALL_CHANNELS) const {
        if (!images_)
            throw Error("the host has no image service (atoll.images version 1); update the host",
                        ATOLL_ERROR_UNSUPPORTED);
        Image image(host_, images_);
        const atoll_status s = images_->load(host_, path.c_str(), channel, &image.raw_);
        if (s != ATOLL_OK) throw Error(image.raw_.error ? image.raw_.error : "image '" + path + "' failed to load", s);
        return image;
    }

    // Decodes `size` bytes of an encoded image (PNG, JPEG...) through the host, under its limits
    // and, when not 0, `max_pixels` (checked from the header); `name` stands for the file in
    // messages. Throws atl::Error with the host's message.
    Image decode_image(const void *data, size_t size, const std::string &name, uint64_t max_pixels = 0,
                       uint32_t channel = ATOLL_IMAGE_ALL_CHANNELS) const {
        if (!images_v2_)
            throw Error("the host cannot decode images from memory (atoll.images version 2); update the host",
                        ATOLL_ERROR_UNSUPPORTED);
        Image image(host_, images_);
        const atoll_status s =
            images_v2_->load_memory(host_, data, size, name.c_str(), channel, max_pixels, &image.raw_);
        if (s != ATOLL_OK) throw Error(image.raw_.error ? image.raw_.error : name + ": the image failed to decode", s);
        return image;
    }

    // Reads a whole file through the host (paths as documented at ATOLL_SUITE_FILES); throws
    // atl::Error with the host's message, also for a file over max_bytes.
    std::vector<unsigned char> read_file(const std::string &path, uint64_t max_bytes) const {
        if (!files_)
            throw Error("the host has no file service (atoll.files version 1); update the host",
                        ATOLL_ERROR_UNSUPPORTED);
        atoll_file f{};
        f.struct_size = sizeof f;
        const atoll_status s = files_->read(host_, path.c_str(), max_bytes, &f);
        if (s != ATOLL_OK) {
            const std::string why = f.error ? f.error : "file '" + path + "' failed to read";
            files_->release(host_, &f);
            throw Error(why, s);
        }
        std::vector<unsigned char> bytes(f.data, f.data + f.size);
        files_->release(host_, &f);
        return bytes;
    }

private:
    struct PassEntry {
        Host *self;
        std::string name;
        PassFn fn;
        PassSpec spec;
        std::string label; // instance_name's last answer, alive until the next call
    };
    struct ResourceEntry {
        Host *self;
        std::string name;
        std::function<bool(std::array<uint32_t, 3> &)> size;
    };
    struct DrawEntry {
        Host *self;
        std::string name;
        DrawFn fn;
        BoundsFn bounds;
    };
    struct PanelEntry {
        Host *self;
        std::string title;
        PanelFn fn;
    };

    void require_strings(const char *what, const char *name) const {
        if (!params_v2_)
            throw Error(std::string(what) + (name ? std::string(" '") + name + "'" : "") +
                            ": this host's atoll.params suite is version 1, without STRING parameters; "
                            "run the plugin on a host with atoll.params version 2",
                        ATOLL_ERROR_UNSUPPORTED);
    }

    // Runs a callback of one of this host's entries (a pass, drawable, panel or resource): what it
    // throws is logged under `where` and becomes an error status.
    template <class Entry, class F>
    static atoll_status guard(Entry *e, const std::string &where, F &&f) {
        return detail::guarded([e](const std::string &m) { e->self->error(m); }, where.c_str(), std::forward<F>(f));
    }
    // The same for a callback that answers a value: `fallback` when it throws.
    template <class Entry, class T, class F>
    static T guarded_value(Entry *e, T fallback, F &&f) {
        T out = fallback;
        guard(e, e->name, [&] { out = f(); });
        return out;
    }

    void require_entities(const char *what, const char *name) const {
        if (!registry_v2_ || !entities_)
            throw Error(std::string(what) + (name ? std::string(" '") + name + "'" : "") +
                            ": this host has no entities (atoll.registry version 2 and atoll.entities "
                            "version 1); run the plugin on a newer host",
                        ATOLL_ERROR_UNSUPPORTED);
    }

    static void check(atoll_status s, const char *what, const char *name) {
        if (s != ATOLL_OK)
            throw Error(std::string(what) + (name ? std::string(" '") + name + "'" : "") +
                            " was refused by the host (see its message above)",
                        s);
    }

    atoll_host *host_;
    const atoll_core_suite_v1 *core_ = nullptr;
    const atoll_registry_suite_v1 *registry_ = nullptr;
    const atoll_registry_suite_v2 *registry_v2_ = nullptr; // NULL on a v1 host: no entity kinds
    const atoll_entities_suite_v1 *entities_ = nullptr;
    const atoll_params_suite_v1 *params_ = nullptr;
    const atoll_params_suite_v2 *params_v2_ = nullptr; // NULL on a v1 host: no STRING parameters
    const atoll_shaders_suite_v1 *shaders_ = nullptr;
    const atoll_images_suite_v1 *images_ = nullptr;
    const atoll_images_suite_v2 *images_v2_ = nullptr;
    const atoll_files_suite_v1 *files_ = nullptr; // NULL on a host without atoll.files
    std::vector<std::unique_ptr<PassEntry>> passes_;
    std::vector<std::unique_ptr<DrawEntry>> drawables_;
    std::vector<std::unique_ptr<PanelEntry>> panels_;
    std::vector<std::unique_ptr<ResourceEntry>> resources_;
};

inline atoll_value Entity::get(Param p) const { return host_->entity_value(kind_, index_, p); }
inline std::string Entity::get_string(Param p) const { return host_->entity_string(kind_, index_, p); }

// Base class of a C++ plugin. The constructor runs inside the host's init call, with `host`
// ready; throw atl::Error to refuse. The destructor runs at shutdown, with GL current.
class Plugin {
public:
    explicit Plugin(Host &host) : host_(host) {}
    virtual ~Plugin() = default;
    Plugin(const Plugin &) = delete;
    Plugin &operator=(const Plugin &) = delete;

protected:
    Host &host() const { return host_; }

private:
    Host &host_;
};

namespace detail {
// Per-library state behind the generated entry point.
template <class P>
struct Entry {
    static inline atoll_get_suite_fn get_suite = nullptr;
    struct Instance {
        std::unique_ptr<Host> host;
        std::unique_ptr<P> plugin;
    };

    static void log_raw(atoll_host *host, const std::string &message) {
        if (!get_suite) return;
        auto core = static_cast<const atoll_core_suite_v1 *>(get_suite(ATOLL_SUITE_CORE, ATOLL_SUITE_CORE_VERSION));
        if (core) core->log(host, ATOLL_LOG_ERROR, message.c_str());
    }

    static atoll_status init(atoll_host *h, void **user) {
        auto instance = std::make_unique<Instance>();
        atoll_status s = guarded([h](const std::string &m) { log_raw(h, m); }, "init",
                                 [&] {
                                     instance->host = std::make_unique<Host>(h, get_suite);
                                     instance->plugin = std::make_unique<P>(*instance->host);
                                 });
        if (s == ATOLL_OK) *user = instance.release();
        return s;
    }

    static void shutdown(void *user) {
        auto *instance = static_cast<Instance *>(user);
        atoll_host *h = instance->host ? instance->host->raw() : nullptr;
        guarded([h](const std::string &m) { log_raw(h, m); }, "shutdown", [&] { instance->plugin.reset(); });
        delete instance;
    }

    static atoll_status negotiate(atoll_negotiation *n, const PluginInfo &meta) noexcept {
        if (!n || n->struct_size < offsetof(atoll_negotiation, info) + sizeof(n->info)) return ATOLL_ERROR_INVALID;
        static std::vector<const char *> depends, provides;
        static atoll_plugin_info info;
        depends = meta.depends;
        depends.push_back(nullptr);
        provides = meta.provides;
        provides.push_back(nullptr);
        info = desc<atoll_plugin_info>();
        info.id = meta.id;
        info.name = meta.name;
        info.version_major = meta.major;
        info.version_minor = meta.minor;
        info.version_patch = meta.patch;
        info.description = meta.description;
        info.depends = depends.data();
        info.provides = provides.data();
        info.init = &init;
        info.shutdown = &shutdown;
        n->info = &info;
        n->abi_version = ATOLL_ABI_VERSION;
        if (ATOLL_ABI_VERSION < n->host_abi_min || ATOLL_ABI_VERSION > n->host_abi_max) return ATOLL_ERROR_ABI;
        get_suite = n->get_suite;
        return ATOLL_OK;
    }
};
} // namespace detail
} // namespace atl

// In a static build (ATOLL_STATIC_PLUGINS) each plugin gets a unique entry symbol, set by the
// build through ATOLL_PLUGIN_ENTRY_NAME, which the host's static table refers to.
#ifdef ATOLL_PLUGIN_ENTRY_NAME
#define ATOLL_DETAIL_ENTRY_NAME ATOLL_PLUGIN_ENTRY_NAME
#else
#define ATOLL_DETAIL_ENTRY_NAME atoll_plugin_negotiate
#endif

// Defines the plugin's entry point. CLASS derives from atl::Plugin and has a static
// `atl::PluginInfo info()`.
#define ATOLL_PLUGIN(CLASS)                                                                                            \
    extern "C" ATOLL_EXPORT atoll_status ATOLL_DETAIL_ENTRY_NAME(atoll_negotiation *n) {                               \
        static const ::atl::PluginInfo meta = CLASS::info();                                                           \
        return ::atl::detail::Entry<CLASS>::negotiate(n, meta);                                                        \
    }

#endif // ATOLL_PLUGIN_HPP

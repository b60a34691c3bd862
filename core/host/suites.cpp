// The C suites a plugin calls (atoll.core, .registry, .params, .entities, .shaders) and the
// services a running pass gets. Each checks what the plugin passed before touching the record.
#include "host/host_impl.hpp"
#include "host/gl_state.hpp"
#include "host/image_suite.hpp"

#include "gl/shader_program.hpp"
#include "util/log.hpp"

#include "atoll/hash.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

using atl::params::ParamError;

namespace atl::host {
namespace {

// Size-checked copy of a plugin descriptor (OBS's rule, size checked first): fields beyond the
// plugin's struct_size stay zero; a struct too small for the required fields is refused.
template <class T>
bool copy_sized(const T *in, size_t required_end, T &out, std::string &error) {
    if (!in) {
        error = "descriptor is NULL";
        return false;
    }
    if (in->struct_size < required_end) {
        error = "struct_size is " + std::to_string(in->struct_size) +
                " bytes, but the required "
                "fields end at byte " +
                std::to_string(required_end) + "; zero-initialise the descriptor and set struct_size = sizeof(it)";
        return false;
    }
    std::memset(&out, 0, sizeof out);
    std::memcpy(&out, in, std::min<size_t>(in->struct_size, sizeof out));
    out.struct_size = sizeof out;
    return true;
}
#define ATOLL_END_OF(T, member) (offsetof(T, member) + sizeof(((T *)nullptr)->member))

std::vector<std::string> string_list(const char *const *list) {
    std::vector<std::string> out;
    for (size_t k = 0; list && list[k]; ++k) out.emplace_back(list[k]);
    return out;
}

} // namespace

void core_log(atoll_host *h, atoll_log_level level, const char *message) {
    const std::string who = h ? h->id : std::string("unknown plugin");
    const std::string text = who + ": " + (message ? message : "(null message)");
    auto l = level == ATOLL_LOG_ERROR     ? log::Level::error
             : level == ATOLL_LOG_WARNING ? log::Level::warning
             : level == ATOLL_LOG_INFO    ? log::Level::info
                                          : log::Level::debug;
    if (h && level == ATOLL_LOG_ERROR) {
        h->last_error = message ? message : "";
        if (h->in_init) h->init_errors.push_back(h->last_error);
        if (h->in_pass) return; // the executor reports it with the pass's name, once
    }
    log::write(l, text);
}

namespace {

atoll_proc core_gl_proc(const char *name) { return tracking_proc_address(name); }

const char *core_resource_dir(atoll_host *h) { return h ? h->resource_dir.c_str() : ""; }

atoll_status refuse(atoll_host *h, const std::string &what) {
    core_log(h, ATOLL_LOG_ERROR, what.c_str());
    return ATOLL_ERROR_INVALID;
}

bool check_registration(atoll_host *h, const char *what) {
    if (!h) return false;
    if (!h->in_init) {
        refuse(h, std::string(what) + " called outside init; register everything during init");
        return false;
    }
    return true;
}

atoll_status reg_add_parameter(atoll_host *h, const atoll_param_desc *desc, atoll_param_id *out) {
    if (!check_registration(h, "add_parameter")) return ATOLL_ERROR_INVALID;
    try {
        const atoll_param_id id = h->schema.add(desc);
        h->values = params::ParamValues::defaults(h->schema);
        if (out) *out = id;
        return ATOLL_OK;
    } catch (const std::exception &e) {
        return refuse(h, std::string("add_parameter: ") + e.what());
    }
}

atoll_status reg_add_entity_kind(atoll_host *h, const atoll_entity_kind_desc *desc, atoll_entity_kind *out) {
    if (!check_registration(h, "add_entity_kind")) return ATOLL_ERROR_INVALID;
    atoll_entity_kind_desc d;
    std::string error;
    if (!copy_sized(desc, ATOLL_END_OF(atoll_entity_kind_desc, name), d, error))
        return refuse(h, "add_entity_kind: " + error);
    const std::string name = d.name ? d.name : "";
    if (!params::valid_name(name))
        return refuse(h, "add_entity_kind: name '" + name + "' must be [a-z][a-z0-9_]*, at most 64 bytes");
    for (const auto &k : h->kinds)
        if (k->name() == name) return refuse(h, "add_entity_kind: kind '" + name + "' is declared twice");
    h->kinds.push_back(
        std::make_unique<params::EntityKind>(h->short_name, name, d.max_count ? d.max_count : ATOLL_ENTITY_MAX_DEFAULT,
                                             d.label ? d.label : name, d.description ? d.description : ""));
    if (out) *out = static_cast<atoll_entity_kind>(h->kinds.size());
    return ATOLL_OK;
}

atoll_status reg_add_entity_parameter(atoll_host *h, atoll_entity_kind kind, const atoll_param_desc *desc,
                                      atoll_param_id *out) {
    if (!check_registration(h, "add_entity_parameter")) return ATOLL_ERROR_INVALID;
    auto *k = h->kind(kind);
    if (!k)
        return refuse(h, "add_entity_parameter: no entity kind with id " + std::to_string(kind) +
                             "; pass the id add_entity_kind returned");
    try {
        const atoll_param_id id = k->schema().add(desc);
        if (out) *out = id;
        return ATOLL_OK;
    } catch (const std::exception &e) {
        return refuse(h, std::string("add_entity_parameter: ") + e.what());
    }
}

atoll_status reg_add_resource(atoll_host *h, const atoll_resource_desc *desc) {
    if (!check_registration(h, "add_resource")) return ATOLL_ERROR_INVALID;
    atoll_resource_desc d;
    std::string error;
    if (!copy_sized(desc, ATOLL_END_OF(atoll_resource_desc, format), d, error))
        return refuse(h, "add_resource: " + error);
    if (!d.name || !*d.name) return refuse(h, "add_resource: name is required");
    if (d.format >= ATOLL_FORMAT_COUNT)
        return refuse(h, "add_resource '" + std::string(d.name) + "': unknown format " + std::to_string(d.format));
    // Buffers may be as large as GL 4.3 guarantees for a storage block (128 MiB).
    const uint32_t max_width = d.format == ATOLL_FORMAT_BUFFER ? (1u << 27) : 16384u;
    if (!(d.scale >= 0.0f && d.scale <= 16.0f) || d.width > max_width || d.height > 16384)
        return refuse(h, "add_resource '" + std::string(d.name) +
                             "': size out of range (scale in [0, 16], width and height <= 16384, "
                             "buffers <= 128 MiB)");
    if (d.format == ATOLL_FORMAT_BUFFER) {
        if (d.width == 0 || d.height != 0)
            return refuse(h, "add_resource '" + std::string(d.name) +
                                 "': a buffer needs width = its size in bytes and height = 0");
    } else if ((d.width == 0) != (d.height == 0)) {
        return refuse(h, "add_resource '" + std::string(d.name) +
                             "': give both width and height, or neither (output size)");
    }
    graph::ResourceInfo r;
    r.name = d.name;
    r.format = d.format;
    r.width = d.width;
    r.height = d.height;
    r.scale = d.scale == 0.0f ? 1.0f : d.scale;
    r.layers = d.layers;
    if (d.layers > 0 && (d.format == ATOLL_FORMAT_BUFFER))
        return refuse(h, "add_resource '" + r.name + "': a buffer has no layers; set layers = 0");
    r.cube = (d.flags & ATOLL_RESOURCE_CUBE) != 0;
    if (r.cube && (d.format == ATOLL_FORMAT_BUFFER || d.format == ATOLL_FORMAT_DEPTH32F ||
                   d.format == ATOLL_FORMAT_DEPTH24_STENCIL8 || d.layers > 0 || d.width == 0 || d.width != d.height))
        return refuse(h, "add_resource '" + r.name +
                             "': a cube map (ATOLL_RESOURCE_CUBE) is a colour texture with width == height given "
                             "and layers = 0");
    // Buffers hold data a pass uploads when it changes (light lists), so they always persist.
    r.persistent = (d.flags & ATOLL_RESOURCE_PERSISTENT) != 0 || d.format == ATOLL_FORMAT_BUFFER;
    if (r.name == "scene.color" || r.name == "scene.depth")
        return refuse(h, "add_resource: '" + r.name + "' belongs to the host; use it without declaring it");
    for (const auto &other : h->impl->plugins)
        for (const auto &existing : other->resources)
            if (existing.info.name == r.name)
                return refuse(h, "add_resource: '" + r.name + "' is already declared by plugin '" + other->id + "'");
    for (const auto &existing : h->resources)
        if (existing.info.name == r.name) return refuse(h, "add_resource: '" + r.name + "' is declared twice");
    h->resources.push_back({r, d.get_size, d.user});
    return ATOLL_OK;
}

atoll_status reg_add_pass(atoll_host *h, const atoll_pass_desc *desc) {
    if (!check_registration(h, "add_pass")) return ATOLL_ERROR_INVALID;
    atoll_host::Pass pass;
    std::string error;
    if (!copy_sized(desc, ATOLL_END_OF(atoll_pass_desc, user), pass.desc, error))
        return refuse(h, "add_pass: " + error);
    if (!pass.desc.name || !*pass.desc.name) return refuse(h, "add_pass: name is required");
    const std::string name = pass.desc.name;
    if (!pass.desc.execute) return refuse(h, "add_pass '" + name + "': execute is NULL");
    for (const auto &other : h->impl->plugins)
        for (const auto &existing : other->passes)
            if (existing.info.name == name)
                return refuse(h, "add_pass: a pass named '" + name + "' already exists (plugin '" + other->id +
                                     "'); pass names are global, prefix them with the plugin name");
    pass.info.name = name;
    pass.info.owner = h->id;
    pass.info.reads = string_list(pass.desc.reads);
    pass.info.writes = string_list(pass.desc.writes);
    pass.info.optional_reads = string_list(pass.desc.optional_reads);
    pass.info.side_effect = (pass.desc.flags & ATOLL_PASS_SIDE_EFFECT) != 0;
    pass.info.order = pass.desc.order;
    if (pass.info.writes.empty() && !pass.info.side_effect)
        return refuse(h, "add_pass '" + name +
                             "': writes nothing and has no side effect, so it "
                             "would always be culled");
    pass.desc.name = nullptr;
    pass.desc.reads = pass.desc.writes = pass.desc.optional_reads = nullptr;
    h->passes.push_back(std::move(pass));
    return ATOLL_OK;
}

atoll_status reg_add_drawable(atoll_host *h, const atoll_drawable_desc *desc) {
    if (!check_registration(h, "add_drawable")) return ATOLL_ERROR_INVALID;
    atoll_host::Drawable d;
    std::string error;
    if (!copy_sized(desc, ATOLL_END_OF(atoll_drawable_desc, user), d.desc, error))
        return refuse(h, "add_drawable: " + error);
    if (!d.desc.name || !*d.desc.name) return refuse(h, "add_drawable: name is required");
    d.name = d.desc.name;
    d.desc.name = nullptr;
    if (!d.desc.draw) return refuse(h, "add_drawable '" + d.name + "': draw is NULL");
    if (!(d.desc.phases & (ATOLL_PHASE_DEPTH | ATOLL_PHASE_COLOR)))
        return refuse(h, "add_drawable '" + d.name + "': phases must include ATOLL_PHASE_DEPTH or ATOLL_PHASE_COLOR");
    h->drawables.push_back(std::move(d));
    return ATOLL_OK;
}

atoll_status reg_add_panel(atoll_host *h, const atoll_panel_desc *desc) {
    if (!check_registration(h, "add_panel")) return ATOLL_ERROR_INVALID;
    atoll_host::Panel p;
    std::string error;
    if (!copy_sized(desc, ATOLL_END_OF(atoll_panel_desc, user), p.desc, error)) return refuse(h, "add_panel: " + error);
    if (!p.desc.title || !*p.desc.title) return refuse(h, "add_panel: title is required");
    p.title = p.desc.title;
    p.desc.title = nullptr;
    if (!p.desc.draw) return refuse(h, "add_panel '" + p.title + "': draw is NULL");
    h->panels.push_back(std::move(p));
    return ATOLL_OK;
}

atoll_status params_get(atoll_host *h, atoll_param_id id, atoll_value *out) {
    if (!h || !out) return ATOLL_ERROR_INVALID;
    if (id == 0 || id > h->schema.size()) {
        core_log(h, ATOLL_LOG_ERROR, ("params.get: no parameter with id " + std::to_string(id)).c_str());
        return ATOLL_ERROR_NOT_FOUND;
    }
    *out = h->values.values[id - 1];
    return ATOLL_OK;
}

uint64_t params_generation(atoll_host *h) { return h ? h->generation : 0; }

// The index of a STRING parameter of `schema`, or -1 after logging why not.
long string_index(atoll_host *h, const params::Schema &schema, atoll_param_id id, const char *what) {
    if (id == 0 || id > schema.size()) {
        core_log(h, ATOLL_LOG_ERROR, (std::string(what) + ": no parameter with id " + std::to_string(id)).c_str());
        return -1;
    }
    const auto &decl = schema.decls()[id - 1];
    if (decl.type != ATOLL_PARAM_STRING) {
        core_log(h, ATOLL_LOG_ERROR,
                 (std::string(what) + ": " + decl.full_name() + " is a " + params::type_name(decl.type) +
                  ", not a string; read it with get")
                     .c_str());
        return -1;
    }
    return static_cast<long>(id - 1);
}

atoll_status params_get_string(atoll_host *h, atoll_param_id id, const char **out) {
    if (!h || !out) return ATOLL_ERROR_INVALID;
    const long k = string_index(h, h->schema, id, "params.get_string");
    if (k < 0) return ATOLL_ERROR_NOT_FOUND;
    *out = h->values.texts[k].c_str();
    return ATOLL_OK;
}

atoll_status params_set_string(atoll_host *h, atoll_param_id id, const char *value) {
    if (!h || !value) return ATOLL_ERROR_INVALID;
    const long k = string_index(h, h->schema, id, "params.set_string");
    if (k < 0) return ATOLL_ERROR_NOT_FOUND;
    try {
        h->values.set_string(h->schema, static_cast<size_t>(k), value);
    } catch (const ParamError &e) {
        core_log(h, ATOLL_LOG_ERROR, (std::string("params.set_string: ") + e.what()).c_str());
        return ATOLL_ERROR_INVALID;
    }
    h->changed();
    return ATOLL_OK;
}

// The entity at `index` of the plugin's kind, or nullptr after logging why not.
const params::Entity *entity_at(atoll_host *h, atoll_entity_kind kind, uint32_t index, const char *what,
                                const params::EntityKind **kind_out = nullptr) {
    const auto *k = h->kind(kind);
    if (!k) {
        core_log(h, ATOLL_LOG_ERROR, (std::string(what) + ": no entity kind with id " + std::to_string(kind)).c_str());
        return nullptr;
    }
    if (index >= k->entities().size()) {
        core_log(h, ATOLL_LOG_ERROR,
                 (std::string(what) + ": " + k->full_name() + " has " + std::to_string(k->entities().size()) +
                  " entities, no index " + std::to_string(index) + "; loop below count()")
                     .c_str());
        return nullptr;
    }
    if (kind_out) *kind_out = k;
    return &k->entities()[index];
}

uint32_t entities_count(atoll_host *h, atoll_entity_kind kind) {
    const auto *k = h ? h->kind(kind) : nullptr;
    return k ? static_cast<uint32_t>(k->entities().size()) : 0;
}

uint64_t entities_generation(atoll_host *h, atoll_entity_kind kind) {
    const auto *k = h ? h->kind(kind) : nullptr;
    return k ? k->generation() : 0;
}

atoll_status entities_info(atoll_host *h, atoll_entity_kind kind, uint32_t index, atoll_entity_info *out) {
    if (!h || !out || out->struct_size < ATOLL_END_OF(atoll_entity_info, name)) return ATOLL_ERROR_INVALID;
    const auto *e = entity_at(h, kind, index, "entities.info");
    if (!e) return ATOLL_ERROR_NOT_FOUND;
    out->id = e->id;
    out->name = e->name.c_str();
    return ATOLL_OK;
}

atoll_status entities_get(atoll_host *h, atoll_entity_kind kind, uint32_t index, atoll_param_id param,
                          atoll_value *out) {
    if (!h || !out) return ATOLL_ERROR_INVALID;
    const params::EntityKind *k = nullptr;
    const auto *e = entity_at(h, kind, index, "entities.get", &k);
    if (!e) return ATOLL_ERROR_NOT_FOUND;
    if (param == 0 || param > k->schema().size()) {
        core_log(h, ATOLL_LOG_ERROR,
                 ("entities.get: " + k->full_name() + " has no parameter with id " + std::to_string(param)).c_str());
        return ATOLL_ERROR_NOT_FOUND;
    }
    *out = e->values.values[param - 1];
    return ATOLL_OK;
}

atoll_status entities_get_string(atoll_host *h, atoll_entity_kind kind, uint32_t index, atoll_param_id param,
                                 const char **out) {
    if (!h || !out) return ATOLL_ERROR_INVALID;
    const params::EntityKind *k = nullptr;
    const auto *e = entity_at(h, kind, index, "entities.get_string", &k);
    if (!e) return ATOLL_ERROR_NOT_FOUND;
    const long i = string_index(h, k->schema(), param, "entities.get_string");
    if (i < 0) return ATOLL_ERROR_NOT_FOUND;
    *out = e->values.texts[i].c_str();
    return ATOLL_OK;
}

// A stage's file: "atoll/..." is one of the SDK's shaders, found where #include "atoll/..." is;
// anything else belongs to the plugin.
std::filesystem::path stage_path(const atoll_host *h, const std::filesystem::path &relative) {
    if (*relative.begin() == "atoll") {
        const auto dirs = h->impl->shader_dirs();
        for (const auto &dir : dirs)
            if (std::filesystem::exists(dir / relative)) return dir / relative;
        if (!dirs.empty()) return dirs.front() / relative; // its build fails naming this path
    }
    return std::filesystem::path(h->resource_dir) / relative;
}

atoll_status shaders_build(atoll_host *h, const atoll_shader_source *stages, uint32_t count, uint32_t *program) {
    if (!h || !program) return ATOLL_ERROR_INVALID;
    *program = 0;
    std::vector<gl::StageSource> sources;
    for (uint32_t k = 0; k < count; ++k) {
        atoll_shader_source s;
        std::string error;
        if (!copy_sized(stages ? &stages[k] : nullptr, ATOLL_END_OF(atoll_shader_source, path), s, error))
            return refuse(h, "build_program: stage " + std::to_string(k) + ": " + error);
        if (!s.path || s.stage >= ATOLL_STAGE_COUNT)
            return refuse(h, "build_program: stage " + std::to_string(k) + " needs a path and a valid stage");
        std::filesystem::path path = s.path;
        if (path.is_relative()) path = stage_path(h, path);
        sources.push_back({s.stage, path, s.defines ? s.defines : ""});
    }
    std::string log_text;
    // Kept once per distinct build, so a plugin that rebuilds variants does not grow the list.
    auto same = [&](const std::vector<gl::StageSource> &b) {
        return std::equal(b.begin(), b.end(), sources.begin(), sources.end(), [](const auto &x, const auto &y) {
            return x.stage == y.stage && x.file == y.file && x.defines == y.defines;
        });
    };
    if (std::none_of(h->shader_builds.begin(), h->shader_builds.end(), same)) h->shader_builds.push_back(sources);
    const GLuint p = gl::build_program(sources, h->impl->shader_dirs(), log_text, &h->impl->program_cache);
    if (!p) return refuse(h, "shader program failed to build:\n" + log_text);
    if (!log_text.empty()) core_log(h, ATOLL_LOG_DEBUG, log_text.c_str());
    h->ledger.add(GlObject::program, p);
    *program = p;
    return ATOLL_OK;
}

// The GL name of a resource the running pass declared and the graph resolved, of the kind
// asked for; 0 for anything else, so a plugin cannot reach resources behind the graph's back.
uint32_t declared_object(const atoll_pass_context *ctx, const char *name, bool buffer) {
    if (!ctx || !name) return 0;
    const auto *e = reinterpret_cast<const ExecContext *>(ctx);
    const auto &info = e->impl->pass_infos[e->index];
    auto in = [&](const std::vector<std::string> &v) { return std::find(v.begin(), v.end(), name) != v.end(); };
    if (!in(info.reads) && !in(info.writes) && !(in(info.optional_reads) && e->impl->is_written(name))) return 0;
    const auto it = e->impl->resources.find(name);
    if (it == e->impl->resources.end() || (it->second.format == ATOLL_FORMAT_BUFFER) != buffer) return 0;
    return buffer ? e->impl->buffer_of(it->second) : e->impl->texture_of(name);
}

uint32_t svc_texture(const atoll_pass_context *ctx, const char *name) { return declared_object(ctx, name, false); }
uint32_t svc_buffer(const atoll_pass_context *ctx, const char *name) { return declared_object(ctx, name, true); }

bool selected(const atoll_host::Drawable &d, uint32_t phase, uint32_t selection) {
    const uint32_t kind = d.desc.flags & ATOLL_DRAWABLE_ANIMATED ? ATOLL_DRAWABLES_ANIMATED : ATOLL_DRAWABLES_STILL;
    return (d.desc.phases & phase) && (selection & kind);
}

void svc_draw_drawables_selected(const atoll_pass_context *ctx, uint32_t phase, const atoll_camera *camera,
                                 uint32_t selection) {
    if (!ctx) return;
    const auto *e = reinterpret_cast<const ExecContext *>(ctx);
    atoll_draw_context dc;
    std::memset(&dc, 0, sizeof dc);
    dc.struct_size = sizeof dc;
    dc.phase = phase;
    dc.camera = camera ? camera : ctx->camera;
    dc.time = ctx->time;
    dc.frame = ctx->frame;
    // Drawables draw depth-tested in every phase: the host turns the test on around them and
    // gives the pass back its own setting.
    const bool pass_depth_test = glIsEnabled(GL_DEPTH_TEST);
    glEnable(GL_DEPTH_TEST);
    for (const auto &p : e->impl->plugins) {
        if (!p->enabled) continue;
        for (const auto &d : p->drawables) {
            if (!selected(d, phase, selection)) continue;
            const bool check_state = gl_state_checks_enabled() && e->impl->drawable_state_leak.empty();
            const GlState before = check_state ? GlState::capture() : GlState{};
            {
                LedgerScope scope(&p->ledger);
                if (d.desc.draw(d.desc.user, &dc) != ATOLL_OK)
                    log::error(p->id + ": drawable '" + d.name + "' failed to draw");
            }
            // Reported by the pass that asked for the drawing, once its execute returns: this
            // is a callback from plugin code, which no exception may cross.
            if (check_state)
                if (const std::string leaked = describe_changes(before, GlState::capture()); !leaked.empty())
                    e->impl->drawable_state_leak =
                        "drawable '" + d.name + "' of plugin '" + p->id +
                        "' did not leave the GL state as it found it: " + leaked +
                        "; restore what it changes before it returns (docs/writing-a-plugin.md, GL state)";
        }
    }
    if (!pass_depth_test) glDisable(GL_DEPTH_TEST);
}

void svc_draw_drawables(const atoll_pass_context *ctx, uint32_t phase, const atoll_camera *camera) {
    svc_draw_drawables_selected(ctx, phase, camera, ATOLL_DRAWABLES_ALL);
}

atoll_draw_context draw_context_of(const atoll_pass_context *ctx, uint32_t phase) {
    atoll_draw_context dc;
    std::memset(&dc, 0, sizeof dc);
    dc.struct_size = sizeof dc;
    dc.phase = phase;
    dc.camera = ctx->camera;
    dc.time = ctx->time;
    dc.frame = ctx->frame;
    return dc;
}

// The drawable's box now: get_bounds when it has one (0: draws nothing now), else the static
// box (0 when it is all zero, i.e. unknown). `known` tells the two zeros apart.
bool drawable_bounds(const atoll_host::Drawable &d, const atoll_draw_context &dc, float mn[3], float mx[3],
                     bool &known) {
    known = true;
    if (d.desc.get_bounds) return d.desc.get_bounds(d.desc.user, &dc, mn, mx) != 0;
    bool zero = true;
    for (int k = 0; k < 3; ++k) {
        mn[k] = d.desc.bounds_min[k], mx[k] = d.desc.bounds_max[k];
        zero = zero && mn[k] == 0.0f && mx[k] == 0.0f;
    }
    known = !zero;
    return known;
}

uint64_t svc_drawables_generation_selected(const atoll_pass_context *ctx, uint32_t phase, uint32_t selection) {
    if (!ctx) return 0;
    const auto *e = reinterpret_cast<const ExecContext *>(ctx);
    const atoll_draw_context dc = draw_context_of(ctx, phase);
    atl::Hash h; // over (plugin, enabled, generation[, view][, time])
    for (size_t k = 0; k < e->impl->plugins.size(); ++k) {
        const auto &p = e->impl->plugins[k];
        if (std::none_of(p->drawables.begin(), p->drawables.end(),
                         [&](const auto &d) { return selected(d, phase, selection); }))
            continue;
        h.add(uint64_t(k)).add(uint64_t(p->enabled)).add(p->generation);
        if (!p->enabled) continue;
        for (const auto &d : p->drawables) {
            if (!selected(d, phase, selection)) continue;
            // A drawable that follows the view draws something new whenever the main camera moves.
            if ((d.desc.flags & ATOLL_DRAWABLE_FOLLOWS_VIEW) && ctx->camera)
                h.add(ctx->camera->view).add(ctx->camera->projection);
            // An animated drawable draws something new whenever the time moves (a paused clock
            // keeps the cache), unless it says it draws nothing now.
            if (!selected(d, phase, selection & ATOLL_DRAWABLES_ANIMATED)) continue;
            float mn[3], mx[3];
            bool known;
            LedgerScope scope(&p->ledger);
            if (!d.desc.get_bounds || drawable_bounds(d, dc, mn, mx, known)) h.add(ctx->time);
        }
    }
    return h.value();
}

uint64_t svc_drawables_generation(const atoll_pass_context *ctx, uint32_t phase) {
    return svc_drawables_generation_selected(ctx, phase, ATOLL_DRAWABLES_ALL);
}

uint32_t svc_drawables_bounds(const atoll_pass_context *ctx, uint32_t phase, float bounds_min[3], float bounds_max[3]) {
    if (!ctx || !bounds_min || !bounds_max) return 0;
    const auto *e = reinterpret_cast<const ExecContext *>(ctx);
    const atoll_draw_context dc = draw_context_of(ctx, phase);
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    bool any = false, complete = true;
    for (const auto &p : e->impl->plugins) {
        if (!p->enabled) continue;
        for (const auto &d : p->drawables) {
            if (!(d.desc.phases & phase)) continue;
            float mn[3], mx[3];
            bool known;
            bool drawn;
            {
                LedgerScope scope(&p->ledger);
                drawn = drawable_bounds(d, dc, mn, mx, known);
            }
            // One unusable box makes the union unknown; each drawable is warned about once.
            auto unusable = [&](const char *why) {
                complete = false;
                if (!d.warned_no_bounds) log::warning(p->id + ": drawable '" + d.name + "' " + why);
                d.warned_no_bounds = true;
            };
            if (!known) {
                unusable("declares no bounds, so the union of its phase's boxes is unknown; give it "
                         "bounds_min/bounds_max or get_bounds");
                continue;
            }
            if (!drawn) continue;
            bool finite = true;
            for (int k = 0; k < 3; ++k)
                finite = finite && std::isfinite(mn[k]) && std::isfinite(mx[k]) && mn[k] <= mx[k];
            if (!finite) {
                unusable("gave a non-finite or inverted box; bounds_min must be <= bounds_max, both finite");
                continue;
            }
            any = true;
            for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], mn[k]), hi[k] = std::max(hi[k], mx[k]);
        }
    }
    if (!any || !complete) return 0;
    for (int k = 0; k < 3; ++k) bounds_min[k] = lo[k], bounds_max[k] = hi[k];
    return 1;
}

const atoll_core_suite_v1 k_core = {sizeof(atoll_core_suite_v1), core_log, core_gl_proc, core_resource_dir};
// One table serves v1 and v2 requests: v2 only appends to v1.
const atoll_registry_suite_v2 k_registry = {sizeof(atoll_registry_suite_v2),
                                            reg_add_parameter,
                                            reg_add_resource,
                                            reg_add_pass,
                                            reg_add_drawable,
                                            reg_add_panel,
                                            reg_add_entity_kind,
                                            reg_add_entity_parameter};
const atoll_entities_suite_v1 k_entities = {sizeof(atoll_entities_suite_v1),
                                            entities_count,
                                            entities_generation,
                                            entities_info,
                                            entities_get,
                                            entities_get_string};
// One table serves v1 and v2 requests: v2 only appends to v1.
const atoll_params_suite_v2 k_params = {sizeof(atoll_params_suite_v2), params_get, params_generation, params_get_string,
                                        params_set_string};
const atoll_shaders_suite_v1 k_shaders = {sizeof(atoll_shaders_suite_v1), shaders_build};

} // namespace

const atoll_pass_services k_pass_services = {
    sizeof(atoll_pass_services), svc_texture,          svc_draw_drawables,          svc_buffer,
    svc_drawables_generation,    svc_drawables_bounds, svc_draw_drawables_selected, svc_drawables_generation_selected};

const void *get_suite(const char *name, uint32_t version) {
    if (!name || version == 0) return nullptr;
    struct Entry {
        const char *name;
        uint32_t version;
        const void *table;
    };
    static const Entry entries[] = {
        {ATOLL_SUITE_CORE, ATOLL_SUITE_CORE_VERSION, &k_core},
        {ATOLL_SUITE_REGISTRY, ATOLL_SUITE_REGISTRY_VERSION, &k_registry},
        {ATOLL_SUITE_PARAMS, ATOLL_SUITE_PARAMS_VERSION, &k_params},
        {ATOLL_SUITE_ENTITIES, ATOLL_SUITE_ENTITIES_VERSION, &k_entities},
        {ATOLL_SUITE_SHADERS, ATOLL_SUITE_SHADERS_VERSION, &k_shaders},
        {ATOLL_SUITE_IMAGES, ATOLL_SUITE_IMAGES_VERSION, &k_images_suite},
        {ATOLL_SUITE_FILES, ATOLL_SUITE_FILES_VERSION, &k_files_suite},
    };
    // A suite at version N serves every request for a version up to N.
    for (const auto &e : entries)
        if (std::strcmp(e.name, name) == 0 && version <= e.version) return e.table;
    return nullptr;
}

const char *plugin_resource_dir(atoll_host *h) { return core_resource_dir(h); } // for image_suite.cpp

const std::filesystem::path &plugin_scene_folder(atoll_host *h) {
    static const std::filesystem::path none;
    return h && h->impl ? h->impl->scene_folder : none;
}

} // namespace atl::host

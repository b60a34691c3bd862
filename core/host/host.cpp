#include "host/host.hpp"

#include "gl/gl_context.hpp"
#include "gl/shader_program.hpp"
#include "host/camera.hpp"
#include "host/gl_tracking.hpp"
#include "host/image_suite.hpp"
#include "util/log.hpp"

#include <glad/gl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <set>

using atl::graph::GraphError;
using atl::params::ParamError;
using atl::plugin::LoadError;
using atl::plugin::LoadErrorKind;

// The host's record of one loaded plugin; plugins hold it as an opaque atoll_host*.
struct atoll_host {
    atl::host::Host::Impl *impl = nullptr;
    std::unique_ptr<atl::plugin::Library> library;
    std::string id, short_name, resource_dir;
    void *user = nullptr;
    bool in_init = false;
    bool enabled = true;
    std::vector<std::string> init_errors; // what the plugin logged while its init ran
    atl::host::GlLedger ledger;

    struct Param {
        atl::params::ParamDecl decl;
        atoll_value value;
        std::string text; // STRING parameters (atoll_value has a frozen size)
    };
    std::vector<Param> params;
    uint64_t generation = 1;

    std::vector<atl::graph::ResourceInfo> resources;
    struct Pass {
        atl::graph::PassInfo info;
        atoll_pass_desc desc; // name/reads/writes pointers are not kept: see info
        uint64_t last_hash = 0;
        bool has_run = false;
        bool active = true; // desc.enabled's answer at the last graph compile
    };
    std::vector<Pass> passes;
    struct Drawable {
        std::string name;
        atoll_drawable_desc desc;
        mutable bool warned_no_bounds = false; // logged once, not every frame
    };
    std::vector<Drawable> drawables;
    struct Panel {
        std::string title;
        atoll_panel_desc desc;
    };
    std::vector<Panel> panels;
    std::vector<std::vector<atl::gl::StageSource>> shader_builds; // for Host::check_shaders

    std::string label() const { return "plugin '" + id + "'"; }
};

namespace atl::host {
namespace {

// Size-checked copy of a plugin descriptor (OBS's rule, size checked first): fields beyond the
// plugin's struct_size stay zero; a struct too small for the required fields is refused.
template <class T> bool copy_sized(const T *in, size_t required_end, T &out, std::string &error) {
    if (!in) {
        error = "descriptor is NULL";
        return false;
    }
    if (in->struct_size < required_end) {
        error = "struct_size is " + std::to_string(in->struct_size) + " bytes, but the required "
                "fields end at byte " + std::to_string(required_end) +
                "; zero-initialise the descriptor and set struct_size = sizeof(it)";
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

GLenum internal_format(atoll_format f) {
    switch (f) {
    case ATOLL_FORMAT_RGBA16F: return GL_RGBA16F;
    case ATOLL_FORMAT_RGBA8: return GL_RGBA8;
    case ATOLL_FORMAT_RGBA32F: return GL_RGBA32F;
    case ATOLL_FORMAT_R32F: return GL_R32F;
    case ATOLL_FORMAT_DEPTH32F: return GL_DEPTH_COMPONENT32F;
    case ATOLL_FORMAT_DEPTH24_STENCIL8: return GL_DEPTH24_STENCIL8;
    default: return GL_RGBA16F;
    }
}

bool is_depth(atoll_format f) {
    return f == ATOLL_FORMAT_DEPTH32F || f == ATOLL_FORMAT_DEPTH24_STENCIL8;
}

class GlTextureAllocator final : public graph::TextureAllocator {
public:
    uint32_t create(const graph::TextureKey &key) override {
        GLuint t = 0;
        glCreateTextures(GL_TEXTURE_2D, 1, &t);
        glTextureStorage2D(t, 1, internal_format(key.format), static_cast<GLsizei>(key.width),
                           static_cast<GLsizei>(key.height));
        glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTextureParameteri(t, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTextureParameteri(t, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        return t;
    }
    void destroy(uint32_t texture) override { glDeleteTextures(1, &texture); }
};

// The pass context a plugin sees is the first member, so services can find the rest.
struct ExecContext {
    atoll_pass_context c;
    Host::Impl *impl;
    size_t index; // into pass_infos
};

const void *get_suite(const char *name, uint32_t version);
} // namespace

struct Host::Impl {
    HostOptions options;
    Host *self = nullptr;
    std::vector<std::unique_ptr<atoll_host>> plugins; // load order

    // Graph state
    bool dirty = true;
    std::vector<graph::PassInfo> pass_infos;
    std::vector<std::pair<atoll_host *, size_t>> pass_refs; // parallel to pass_infos
    std::map<std::string, graph::ResourceInfo> resources;
    graph::CompiledGraph compiled;
    GlTextureAllocator allocator;
    graph::TexturePool pool{allocator};
    std::map<std::string, uint32_t> frame_textures;      // transient, this frame
    std::map<std::string, uint32_t> persistent_textures; // kept across frames
    std::map<std::string, uint32_t> buffers;             // ATOLL_FORMAT_BUFFER resources
    std::map<std::vector<uint32_t>, GLuint> framebuffers;
    std::vector<GLuint> queries;
    uint32_t compiled_width = 0, compiled_height = 0;
    std::string compiled_output;
    double time = 0;
    uint64_t frame = 0;

    atoll_host *find(const std::string &name) const {
        const std::string id = plugin::resolve_id(name);
        for (const auto &p : plugins)
            if (p->id == id) return p.get();
        return nullptr;
    }

    atoll_host &require(const std::string &name) const {
        if (auto *p = find(name)) return *p;
        std::string loaded;
        for (const auto &p : plugins) loaded += (loaded.empty() ? "" : ", ") + p->short_name;
        throw ParamError("no plugin '" + name + "' is loaded (loaded: " +
                         (loaded.empty() ? "none" : loaded) + ")");
    }

    atoll_host::Param &require_param(atoll_host &p, const std::string &name) const {
        for (auto &param : p.params)
            if (param.decl.name == name) return param;
        std::string known;
        for (const auto &param : p.params)
            known += (known.empty() ? "" : ", ") + param.decl.name + " (" +
                     params::type_name(param.decl.type) + ")";
        throw ParamError("plugin '" + p.short_name + "' has no parameter '" + name +
                         "'; its parameters: " + (known.empty() ? "none" : known));
    }

    std::vector<std::filesystem::path> shader_dirs() const {
        if (!options.shader_dirs.empty()) return options.shader_dirs;
        return {plugin::install_shader_dir()};
    }

    void load_recursive(const std::string &id, std::vector<std::string> &stack,
                        const std::vector<std::filesystem::path> &dirs);
    atoll_host &adopt(std::unique_ptr<plugin::Library> lib);
    void initialise(atoll_host &p);
    void unload(atoll_host &p);
    void compile_graph(const RenderSettings &settings);
    graph::TextureKey key_of(const graph::ResourceInfo &r, const RenderSettings &s) const;
    uint32_t texture_of(const std::string &name) const;
    bool is_written(const std::string &name) const {
        for (const auto &p : pass_infos)
            if (std::find(p.writes.begin(), p.writes.end(), name) != p.writes.end()) return true;
        return false;
    }
    uint32_t buffer_of(const graph::ResourceInfo &r) {
        GLuint &b = buffers[r.name];
        if (!b) {
            glCreateBuffers(1, &b);
            glNamedBufferStorage(b, r.width, nullptr, GL_DYNAMIC_STORAGE_BIT);
        }
        return b;
    }
    void run_pass(const graph::CompiledPass &cp, const RenderSettings &s, FrameStats &stats, size_t slot);
    void release_graph_objects();
    void release_last_use(const graph::CompiledPass &cp) {
        for (const auto &name : cp.last_use) {
            pool.release(frame_textures.at(name));
            frame_textures.erase(name);
        }
    }
};

namespace {
// ---------------------------------------------------------------------------------------------
// Suites: C functions over the plugin record.

void core_log(atoll_host *h, atoll_log_level level, const char *message) {
    const std::string who = h ? h->id : std::string("unknown plugin");
    const std::string text = who + ": " + (message ? message : "(null message)");
    auto l = level == ATOLL_LOG_ERROR     ? log::Level::error
             : level == ATOLL_LOG_WARNING ? log::Level::warning
             : level == ATOLL_LOG_INFO    ? log::Level::info
                                          : log::Level::debug;
    if (h && h->in_init && level == ATOLL_LOG_ERROR) h->init_errors.push_back(message ? message : "");
    log::write(l, text);
}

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
        auto decl = params::copy_declaration(h->short_name, desc);
        for (const auto &p : h->params)
            if (p.decl.name == decl.name)
                return refuse(h, "add_parameter: parameter '" + decl.name + "' is declared twice");
        h->params.push_back({decl, decl.default_value, decl.default_string});
        if (out) *out = static_cast<atoll_param_id>(h->params.size());
        return ATOLL_OK;
    } catch (const std::exception &e) {
        return refuse(h, std::string("add_parameter: ") + e.what());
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
        return refuse(h, "add_resource '" + std::string(d.name) + "': unknown format " +
                             std::to_string(d.format));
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
    // Buffers hold data a pass uploads when it changes (light lists), so they always persist.
    r.persistent = (d.flags & ATOLL_RESOURCE_PERSISTENT) != 0 || d.format == ATOLL_FORMAT_BUFFER;
    if (r.name == "scene.color" || r.name == "scene.depth")
        return refuse(h, "add_resource: '" + r.name + "' belongs to the host; use it without declaring it");
    for (const auto &other : h->impl->plugins)
        for (const auto &existing : other->resources)
            if (existing.name == r.name)
                return refuse(h, "add_resource: '" + r.name + "' is already declared by plugin '" +
                                     other->id + "'");
    h->resources.push_back(r);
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
                return refuse(h, "add_pass: a pass named '" + name + "' already exists (plugin '" +
                                     other->id + "'); pass names are global, prefix them with the plugin name");
    pass.info.name = name;
    pass.info.owner = h->id;
    pass.info.reads = string_list(pass.desc.reads);
    pass.info.writes = string_list(pass.desc.writes);
    pass.info.optional_reads = string_list(pass.desc.optional_reads);
    pass.info.side_effect = (pass.desc.flags & ATOLL_PASS_SIDE_EFFECT) != 0;
    pass.info.order = pass.desc.order;
    if (pass.info.writes.empty() && !pass.info.side_effect)
        return refuse(h, "add_pass '" + name + "': writes nothing and has no side effect, so it "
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
    if (!copy_sized(desc, ATOLL_END_OF(atoll_panel_desc, user), p.desc, error))
        return refuse(h, "add_panel: " + error);
    if (!p.desc.title || !*p.desc.title) return refuse(h, "add_panel: title is required");
    p.title = p.desc.title;
    p.desc.title = nullptr;
    if (!p.desc.draw) return refuse(h, "add_panel '" + p.title + "': draw is NULL");
    h->panels.push_back(std::move(p));
    return ATOLL_OK;
}

atoll_status params_get(atoll_host *h, atoll_param_id id, atoll_value *out) {
    if (!h || !out) return ATOLL_ERROR_INVALID;
    if (id == 0 || id > h->params.size()) {
        core_log(h, ATOLL_LOG_ERROR, ("params.get: no parameter with id " + std::to_string(id)).c_str());
        return ATOLL_ERROR_NOT_FOUND;
    }
    *out = h->params[id - 1].value;
    return ATOLL_OK;
}

uint64_t params_generation(atoll_host *h) { return h ? h->generation : 0; }

atoll_host::Param *string_param(atoll_host *h, atoll_param_id id, const char *what) {
    if (id == 0 || id > h->params.size()) {
        core_log(h, ATOLL_LOG_ERROR, (std::string(what) + ": no parameter with id " + std::to_string(id)).c_str());
        return nullptr;
    }
    auto &param = h->params[id - 1];
    if (param.decl.type != ATOLL_PARAM_STRING) {
        core_log(h, ATOLL_LOG_ERROR, (std::string(what) + ": " + param.decl.full_name() + " is a " +
                                      params::type_name(param.decl.type) + ", not a string; read it with get")
                                         .c_str());
        return nullptr;
    }
    return &param;
}

atoll_status params_get_string(atoll_host *h, atoll_param_id id, const char **out) {
    if (!h || !out) return ATOLL_ERROR_INVALID;
    auto *param = string_param(h, id, "params.get_string");
    if (!param) return ATOLL_ERROR_NOT_FOUND;
    *out = param->text.c_str();
    return ATOLL_OK;
}

atoll_status params_set_string(atoll_host *h, atoll_param_id id, const char *value) {
    if (!h || !value) return ATOLL_ERROR_INVALID;
    auto *param = string_param(h, id, "params.set_string");
    if (!param) return ATOLL_ERROR_NOT_FOUND;
    try {
        param->text = params::check_string(param->decl, value);
    } catch (const ParamError &e) {
        core_log(h, ATOLL_LOG_ERROR, (std::string("params.set_string: ") + e.what()).c_str());
        return ATOLL_ERROR_INVALID;
    }
    ++h->generation;
    return ATOLL_OK;
}

atoll_status shaders_build(atoll_host *h, const atoll_shader_source *stages, uint32_t count,
                           uint32_t *program) {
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
        if (path.is_relative()) path = std::filesystem::path(h->resource_dir) / path;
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
    const GLuint p = gl::build_program(sources, h->impl->shader_dirs(), log_text);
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
    if (!in(info.reads) && !in(info.writes) && !(in(info.optional_reads) && e->impl->is_written(name)))
        return 0;
    const auto it = e->impl->resources.find(name);
    if (it == e->impl->resources.end() || (it->second.format == ATOLL_FORMAT_BUFFER) != buffer) return 0;
    return buffer ? e->impl->buffer_of(it->second) : e->impl->texture_of(name);
}

uint32_t svc_texture(const atoll_pass_context *ctx, const char *name) { return declared_object(ctx, name, false); }
uint32_t svc_buffer(const atoll_pass_context *ctx, const char *name) { return declared_object(ctx, name, true); }

void svc_draw_drawables(const atoll_pass_context *ctx, uint32_t phase, const atoll_camera *camera) {
    if (!ctx) return;
    const auto *e = reinterpret_cast<const ExecContext *>(ctx);
    atoll_draw_context dc;
    std::memset(&dc, 0, sizeof dc);
    dc.struct_size = sizeof dc;
    dc.phase = phase;
    dc.camera = camera ? camera : ctx->camera;
    dc.time = ctx->time;
    dc.frame = ctx->frame;
    for (const auto &p : e->impl->plugins) {
        if (!p->enabled) continue;
        for (const auto &d : p->drawables) {
            if (!(d.desc.phases & phase)) continue;
            LedgerScope scope(&p->ledger);
            if (d.desc.draw(d.desc.user, &dc) != ATOLL_OK)
                log::error(p->id + ": drawable '" + d.name + "' failed to draw");
        }
    }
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

uint64_t svc_drawables_generation(const atoll_pass_context *ctx, uint32_t phase) {
    if (!ctx) return 0;
    const auto *e = reinterpret_cast<const ExecContext *>(ctx);
    const atoll_draw_context dc = draw_context_of(ctx, phase);
    uint64_t h = 1469598103934665603ull; // FNV-1a over (plugin, enabled, generation[, time])
    auto mix = [&](uint64_t v) { h = (h ^ v) * 1099511628211ull; };
    for (size_t k = 0; k < e->impl->plugins.size(); ++k) {
        const auto &p = e->impl->plugins[k];
        if (std::none_of(p->drawables.begin(), p->drawables.end(),
                         [&](const auto &d) { return (d.desc.phases & phase) != 0; }))
            continue;
        for (uint64_t v : {uint64_t(k), uint64_t(p->enabled), p->generation}) mix(v);
        if (!p->enabled) continue;
        // An animated drawable draws something new whenever the time moves (a paused clock
        // keeps the cache), unless it says it draws nothing now.
        for (const auto &d : p->drawables) {
            if (!(d.desc.phases & phase) || !(d.desc.flags & ATOLL_DRAWABLE_ANIMATED)) continue;
            float mn[3], mx[3];
            bool known;
            LedgerScope scope(&p->ledger);
            if (!d.desc.get_bounds || drawable_bounds(d, dc, mn, mx, known)) {
                uint64_t bits;
                std::memcpy(&bits, &ctx->time, sizeof bits);
                mix(bits);
            }
        }
    }
    return h;
}

uint32_t svc_drawables_bounds(const atoll_pass_context *ctx, uint32_t phase, float bounds_min[3],
                              float bounds_max[3]) {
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
            for (int k = 0; k < 3; ++k) finite = finite && std::isfinite(mn[k]) && std::isfinite(mx[k]) && mn[k] <= mx[k];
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
const atoll_registry_suite_v1 k_registry = {sizeof(atoll_registry_suite_v1), reg_add_parameter,
                                            reg_add_resource, reg_add_pass, reg_add_drawable, reg_add_panel};
// One table serves v1 and v2 requests: v2 only appends to v1.
const atoll_params_suite_v2 k_params = {sizeof(atoll_params_suite_v2), params_get, params_generation,
                                        params_get_string, params_set_string};
const atoll_shaders_suite_v1 k_shaders = {sizeof(atoll_shaders_suite_v1), shaders_build};
const atoll_pass_services k_services = {sizeof(atoll_pass_services), svc_texture, svc_draw_drawables, svc_buffer,
                                         svc_drawables_generation, svc_drawables_bounds};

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
        {ATOLL_SUITE_SHADERS, ATOLL_SUITE_SHADERS_VERSION, &k_shaders},
        {ATOLL_SUITE_IMAGES, ATOLL_SUITE_IMAGES_VERSION, &k_images_suite},
    };
    // A suite at version N serves every request for a version up to N.
    for (const auto &e : entries)
        if (std::strcmp(e.name, name) == 0 && version <= e.version) return e.table;
    return nullptr;
}
} // namespace

const char *plugin_resource_dir(atoll_host *h) { return core_resource_dir(h); } // for image_suite.cpp

// ---------------------------------------------------------------------------------------------
// Loading

atoll_host &Host::Impl::adopt(std::unique_ptr<plugin::Library> lib) {
    const auto &d = lib->description();
    for (const auto &p : plugins)
        if (p->id == d.id)
            throw LoadError(LoadErrorKind::duplicate_id,
                            "plugin id '" + d.id + "' is declared by both " + p->library->path().string() +
                                " and " + lib->path().string() + "; ids must be unique");
    auto record = std::make_unique<atoll_host>();
    record->impl = this;
    record->id = d.id;
    record->short_name = plugin::short_name(d.id);
    record->resource_dir = (lib->path().parent_path() / d.id).string();
    record->library = std::move(lib);
    plugins.push_back(std::move(record));
    return *plugins.back();
}

void Host::Impl::initialise(atoll_host &p) {
    p.in_init = true;
    atoll_status status;
    {
        LedgerScope scope(&p.ledger);
        status = p.library->info().init(&p, &p.user);
    }
    p.in_init = false;
    if (status == ATOLL_OK) {
        dirty = true;
        return;
    }
    std::string why;
    for (const auto &m : p.init_errors) why += "\n  " + m;
    const std::string message = p.label() + " (" + p.library->path().string() +
                                ") failed to initialise (status " + std::to_string(status) + ")" +
                                (why.empty() ? std::string(": it gave no reason") : ":" + why);
    p.ledger.release_all();
    auto it = std::find_if(plugins.begin(), plugins.end(), [&](const auto &q) { return q.get() == &p; });
    plugins.erase(it);
    throw LoadError(LoadErrorKind::init_failed, message);
}

void Host::Impl::load_recursive(const std::string &id, std::vector<std::string> &stack,
                                const std::vector<std::filesystem::path> &dirs) {
    if (find(id)) return;
    if (std::find(stack.begin(), stack.end(), id) != stack.end()) {
        std::string cycle;
        for (auto it = std::find(stack.begin(), stack.end(), id); it != stack.end(); ++it) cycle += *it + " -> ";
        throw LoadError(LoadErrorKind::dependency_cycle,
                        "plugin dependencies form a cycle: " + cycle + id + "; break it in the plugins' depends lists");
    }
    std::unique_ptr<plugin::Library> lib;
    try {
        if (const auto *linked = plugin::find_static(id))
            lib = plugin::Library::open_static(*linked, get_suite, options.abi);
        else
            lib = plugin::Library::open(plugin::find_library(id, dirs), get_suite, options.abi);
    } catch (const LoadError &e) {
        if (!stack.empty() && e.kind() == LoadErrorKind::not_found)
            throw LoadError(LoadErrorKind::missing_dependency,
                            "plugin '" + stack.back() + "' depends on '" + id + "', which is not installed: " + e.what());
        throw;
    }
    if (lib->description().id != id)
        throw LoadError(LoadErrorKind::id_mismatch,
                        lib->path().string() + " declares id '" + lib->description().id +
                            "' but its file name says '" + id + "'; rename the file to " +
                            plugin::library_file_name(lib->description().id));
    stack.push_back(id);
    for (const auto &dep : lib->description().depends) load_recursive(dep, stack, dirs);
    stack.pop_back();
    initialise(adopt(std::move(lib)));
}

void Host::Impl::unload(atoll_host &p) {
    for (const auto &other : plugins)
        if (other.get() != &p)
            for (const auto &dep : other->library->description().depends)
                if (dep == p.id)
                    throw LoadError(LoadErrorKind::missing_dependency,
                                    "cannot unload plugin '" + p.id + "': plugin '" + other->id +
                                        "' depends on it; unload that first");
    if (p.library->info().shutdown) {
        LedgerScope scope(&p.ledger);
        p.library->info().shutdown(p.user);
    }
    if (size_t leaked = p.ledger.release_all())
        log::write(log::Level::debug, p.id + ": released " + std::to_string(leaked) +
                                          " GL object(s) the plugin left behind");
    release_graph_objects();
    auto it = std::find_if(plugins.begin(), plugins.end(), [&](const auto &q) { return q.get() == &p; });
    plugins.erase(it); // closes the library last
    dirty = true;
}

void Host::Impl::release_graph_objects() {
    for (auto &[_, fbo] : framebuffers) glDeleteFramebuffers(1, &fbo);
    framebuffers.clear();
    for (auto &[_, t] : frame_textures) pool.release(t);
    frame_textures.clear();
    pool.clear();
}

// ---------------------------------------------------------------------------------------------
// Frame graph execution

graph::TextureKey Host::Impl::key_of(const graph::ResourceInfo &r, const RenderSettings &s) const {
    uint32_t w = r.width, h = r.height;
    if (w == 0) {
        w = std::max(1u, static_cast<uint32_t>(std::lround(s.width * r.scale)));
        h = std::max(1u, static_cast<uint32_t>(std::lround(s.height * r.scale)));
    }
    return {r.format, w, h};
}

uint32_t Host::Impl::texture_of(const std::string &name) const {
    if (auto it = frame_textures.find(name); it != frame_textures.end()) return it->second;
    if (auto it = persistent_textures.find(name); it != persistent_textures.end()) return it->second;
    return 0;
}

void Host::Impl::compile_graph(const RenderSettings &s) {
    if (s.width != compiled_width || s.height != compiled_height) {
        release_graph_objects();
        for (auto &[_, t] : persistent_textures) glDeleteTextures(1, &t);
        persistent_textures.clear();
        for (auto &p : plugins)
            for (auto &pass : p->passes) pass.has_run = false;
    }
    pass_infos.clear();
    pass_refs.clear();
    resources.clear();
    resources["scene.color"] = {"scene.color", ATOLL_FORMAT_RGBA16F, 0, 0, 1.0f, false};
    resources["scene.depth"] = {"scene.depth", ATOLL_FORMAT_DEPTH32F, 0, 0, 1.0f, false};
    for (const auto &p : plugins) {
        for (const auto &r : p->resources) resources[r.name] = r;
        if (!p->enabled) continue;
        for (size_t k = 0; k < p->passes.size(); ++k) {
            auto &pass = p->passes[k];
            pass.active = !pass.desc.enabled || pass.desc.enabled(pass.desc.user) != 0;
            if (!pass.active) continue;
            pass_infos.push_back(pass.info);
            pass_refs.emplace_back(p.get(), k);
        }
    }
    std::vector<graph::ResourceInfo> list;
    for (const auto &[_, r] : resources) list.push_back(r);
    compiled = graph::compile(pass_infos, list, {s.output});
    compiled_width = s.width;
    compiled_height = s.height;
    compiled_output = s.output;
    dirty = false;
}

void Host::Impl::run_pass(const graph::CompiledPass &cp, const RenderSettings &s, FrameStats &stats,
                          size_t slot) {
    auto [owner, index] = pass_refs[cp.pass];
    auto &pass = owner->passes[index];
    PassTiming timing;
    timing.name = pass.info.name;
    timing.plugin = owner->id;

    for (const auto &name : cp.first_use) frame_textures[name] = pool.acquire(key_of(resources.at(name), s));
    std::vector<uint32_t> colors;
    uint32_t depth = 0;
    graph::TextureKey target{ATOLL_FORMAT_RGBA16F, s.width, s.height};
    bool writes_persistent = false;
    for (size_t k = 0; k < pass.info.writes.size(); ++k) {
        const auto &r = resources.at(pass.info.writes[k]);
        if (r.format == ATOLL_FORMAT_BUFFER) { // written through GL calls, not attached
            writes_persistent = true;
            buffer_of(r);
            continue;
        }
        if (r.persistent) {
            writes_persistent = true;
            auto &t = persistent_textures[r.name];
            if (!t) t = allocator.create(key_of(r, s));
        }
        const uint32_t t = texture_of(r.name);
        if (is_depth(r.format)) depth = t;
        else colors.push_back(t);
        if (colors.size() + (depth ? 1 : 0) == 1) target = key_of(r, s);
    }

    ExecContext e;
    std::memset(&e.c, 0, sizeof e.c);
    e.c.struct_size = sizeof e.c;
    e.c.time = time;
    e.c.frame = frame;
    e.c.width = target.width;
    e.c.height = target.height;
    e.c.output_width = s.width;
    e.c.output_height = s.height;
    e.c.services = &k_services;
    e.impl = this;
    e.index = cp.pass;
    atoll_camera camera = make_camera(s.camera, s.width, s.height);
    e.c.camera = &camera;

    // A persistent output whose inputs did not change is not rendered again.
    if (writes_persistent && pass.desc.depends_hash && pass.has_run) {
        LedgerScope scope(&owner->ledger);
        if (pass.desc.depends_hash(pass.desc.user, &e.c) == pass.last_hash) {
            timing.skipped = true;
            stats.passes.push_back(timing);
            release_last_use(cp);
            return;
        }
    }

    // A pass that writes only buffers (or binds its own targets) gets no framebuffer.
    if (!(pass.desc.flags & ATOLL_PASS_NO_FRAMEBUFFER) && (!colors.empty() || depth)) {
        std::vector<uint32_t> attachments = colors;
        attachments.push_back(depth);
        GLuint &fbo = framebuffers[attachments];
        if (!fbo) {
            glCreateFramebuffers(1, &fbo);
            std::vector<GLenum> buffers;
            for (size_t k = 0; k < colors.size(); ++k) {
                glNamedFramebufferTexture(fbo, GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(k), colors[k], 0);
                buffers.push_back(GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(k));
            }
            if (depth) glNamedFramebufferTexture(fbo, GL_DEPTH_ATTACHMENT, depth, 0);
            if (buffers.empty()) glNamedFramebufferDrawBuffer(fbo, GL_NONE);
            else glNamedFramebufferDrawBuffers(fbo, static_cast<GLsizei>(buffers.size()), buffers.data());
            const GLenum fb_status = glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER);
            if (fb_status != GL_FRAMEBUFFER_COMPLETE)
                throw std::runtime_error("pass '" + pass.info.name + "': its written resources do not form a "
                                         "complete framebuffer (GL status " + std::to_string(fb_status) +
                                         "); its colour and depth resources must share one size");
        }
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        e.c.framebuffer = fbo;
        glViewport(0, 0, static_cast<GLsizei>(target.width), static_cast<GLsizei>(target.height));
    }

    glPushDebugGroup(GL_DEBUG_SOURCE_APPLICATION, 0, -1, pass.info.name.c_str());
    // Timestamps around the pass rather than GL_TIME_ELAPSED: llvmpipe's elapsed queries report
    // the end time alone (the start reads as 0) for passes that begin a new scene.
    if (options.timer_queries) {
        if (queries.size() < 2 * (slot + 1)) {
            const size_t old = queries.size();
            queries.resize(2 * (slot + 1));
            glGenQueries(static_cast<GLsizei>(queries.size() - old), queries.data() + old);
        }
        glQueryCounter(queries[2 * slot], GL_TIMESTAMP);
    }
    if (options.sync_passes) glFinish(); // earlier passes' queued work is not billed to this one
    const auto start = std::chrono::steady_clock::now();
    atoll_status status;
    {
        LedgerScope scope(&owner->ledger);
        status = pass.desc.execute(pass.desc.user, &e.c);
    }
    timing.cpu_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (options.sync_passes) {
        glFinish();
        timing.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    }
    if (options.timer_queries) glQueryCounter(queries[2 * slot + 1], GL_TIMESTAMP);
    glPopDebugGroup();
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (status != ATOLL_OK)
        throw std::runtime_error("pass '" + pass.info.name + "' of plugin '" + owner->id +
                                 "' failed (status " + std::to_string(status) + "; its message is above)");
    if (writes_persistent && pass.desc.depends_hash) {
        LedgerScope scope(&owner->ledger);
        pass.last_hash = pass.desc.depends_hash(pass.desc.user, &e.c);
        pass.has_run = true;
    }
    release_last_use(cp);
    stats.passes.push_back(timing);
}

// ---------------------------------------------------------------------------------------------
// Host

Host::Host(HostOptions options) : impl_(std::make_unique<Impl>()) {
    impl_->options = std::move(options);
    impl_->self = this;
}

Host::~Host() {
    while (!impl_->plugins.empty()) {
        try {
            impl_->unload(*impl_->plugins.back());
        } catch (const std::exception &e) {
            log::error(e.what());
            impl_->plugins.pop_back();
        }
    }
    impl_->release_graph_objects();
    for (auto &[_, t] : impl_->persistent_textures) glDeleteTextures(1, &t);
    for (auto &[_, b] : impl_->buffers) glDeleteBuffers(1, &b);
    if (!impl_->queries.empty())
        glDeleteQueries(static_cast<GLsizei>(impl_->queries.size()), impl_->queries.data());
}

void Host::load_plugins(const std::vector<std::string> &names) {
    const auto dirs = plugin::search_dirs(impl_->options.search);
    for (const auto &name : names) {
        std::vector<std::string> stack;
        impl_->load_recursive(plugin::resolve_id(name), stack, dirs);
    }
}

const plugin::PluginDescription &Host::load_file(const std::filesystem::path &file) {
    auto lib = plugin::Library::open(file, get_suite, impl_->options.abi);
    for (const auto &dep : lib->description().depends)
        if (!impl_->find(dep))
            throw LoadError(LoadErrorKind::missing_dependency,
                            "plugin '" + lib->description().id + "' (" + lib->path().string() +
                                ") depends on '" + dep + "', which is not loaded; load it first");
    atoll_host &p = impl_->adopt(std::move(lib));
    impl_->initialise(p);
    return p.library->description();
}

void Host::unload(const std::string &id) {
    if (auto *p = impl_->find(id)) impl_->unload(*p);
}

std::vector<const plugin::PluginDescription *> Host::plugins() const {
    std::vector<const plugin::PluginDescription *> out;
    for (const auto &p : impl_->plugins) out.push_back(&p->library->description());
    return out;
}

bool Host::is_loaded(const std::string &id) const { return impl_->find(id) != nullptr; }

void Host::apply_scene(const scene::Scene &scene) {
    settings_.width = scene.width;
    settings_.height = scene.height;
    settings_.output = scene.output;
    settings_.camera = scene.camera;
    if (!scene.path.empty()) set_scene_folder(std::filesystem::absolute(scene.path).parent_path());
    for (const auto &entry : scene.plugins) {
        const std::string pointer = "/plugins/" + scene::pointer_escape(entry.name);
        try {
            load_plugins({entry.name});
        } catch (const LoadError &e) {
            throw LoadError(e.kind(), scene.where(pointer) + ": " + e.what());
        }
        atoll_host &p = impl_->require(entry.name);
        p.enabled = entry.enabled;
        for (const auto &[key, value] : entry.params.items()) {
            const std::string where = scene.where(pointer + "/params/" + scene::pointer_escape(key));
            try {
                auto &param = impl_->require_param(p, key);
                if (param.decl.type == ATOLL_PARAM_STRING) param.text = params::string_from_json(param.decl, value);
                else param.value = params::from_json(param.decl, value);
            } catch (const ParamError &e) {
                throw scene::SceneError(where + ": " + e.what());
            }
        }
        ++p.generation;
    }
    impl_->dirty = true;
}

void Host::apply_assignment(const std::string &assignment) {
    const auto a = params::parse_assignment(assignment);
    atoll_host &p = impl_->require(a.plugin);
    auto &param = impl_->require_param(p, a.param);
    if (param.decl.type == ATOLL_PARAM_STRING) param.text = params::check_string(param.decl, a.value);
    else param.value = params::from_string(param.decl, a.value);
    ++p.generation;
}

void Host::set_parameter(const std::string &plugin, const std::string &name, const atoll_value &value) {
    atoll_host &p = impl_->require(plugin);
    auto &param = impl_->require_param(p, name);
    if (param.decl.type == ATOLL_PARAM_STRING)
        throw ParamError(param.decl.full_name() + " is a string parameter; set it with set_string_parameter");
    params::check_range(param.decl, value);
    param.value = value;
    ++p.generation;
}

void Host::set_string_parameter(const std::string &plugin, const std::string &name, const std::string &text) {
    atoll_host &p = impl_->require(plugin);
    auto &param = impl_->require_param(p, name);
    if (param.decl.type != ATOLL_PARAM_STRING)
        throw ParamError(param.decl.full_name() + " is a " + params::type_name(param.decl.type) +
                         " parameter, not a string; set it with set_parameter");
    param.text = params::check_string(param.decl, text);
    ++p.generation;
}

std::string Host::string_parameter(const std::string &plugin, const std::string &name) const {
    atoll_host &p = impl_->require(plugin);
    const auto &param = impl_->require_param(p, name);
    if (param.decl.type != ATOLL_PARAM_STRING)
        throw ParamError(param.decl.full_name() + " is a " + params::type_name(param.decl.type) +
                         " parameter, not a string; read it with parameter");
    return param.text;
}

atoll_value Host::parameter(const std::string &plugin, const std::string &name) const {
    atoll_host &p = impl_->require(plugin);
    return impl_->require_param(p, name).value;
}

nlohmann::ordered_json Host::parameter_json(const std::string &plugin, const std::string &name) const {
    atoll_host &p = impl_->require(plugin);
    const auto &param = impl_->require_param(p, name);
    if (param.decl.type == ATOLL_PARAM_STRING) return param.text;
    return params::to_json(param.decl, param.value);
}

void Host::set_parameter_json(const std::string &plugin, const std::string &name, const nlohmann::ordered_json &value) {
    atoll_host &p = impl_->require(plugin);
    auto &param = impl_->require_param(p, name);
    if (param.decl.type == ATOLL_PARAM_STRING) param.text = params::string_from_json(param.decl, value);
    else param.value = params::from_json(param.decl, value);
    ++p.generation;
}

std::vector<const params::ParamDecl *> Host::parameters(const std::string &plugin) const {
    std::vector<const params::ParamDecl *> out;
    for (const auto &param : impl_->require(plugin).params) out.push_back(&param.decl);
    return out;
}

void Host::set_enabled(const std::string &plugin, bool on) {
    atoll_host &p = impl_->require(plugin);
    if (p.enabled != on) impl_->dirty = true;
    p.enabled = on;
}

bool Host::enabled(const std::string &plugin) const { return impl_->require(plugin).enabled; }

FrameStats Host::render_frame(double time, uint64_t frame) {
    const auto start = std::chrono::steady_clock::now();
    FrameStats stats;
    auto &im = *impl_;
    // A pass that switched itself on or off (atoll_pass_desc.enabled) changes the graph.
    for (const auto &p : im.plugins)
        for (const auto &pass : p->passes)
            if (p->enabled && pass.desc.enabled && (pass.desc.enabled(pass.desc.user) != 0) != pass.active)
                im.dirty = true;
    if (im.dirty || settings_.width != im.compiled_width || settings_.height != im.compiled_height ||
        settings_.output != im.compiled_output)
        im.compile_graph(settings_);
    // Last frame's outputs go back to the pool now that nobody will read them.
    for (auto &[_, t] : im.frame_textures) im.pool.release(t);
    im.frame_textures.clear();
    im.time = time;
    im.frame = frame;
    for (size_t k = 0; k < im.compiled.order.size(); ++k) im.run_pass(im.compiled.order[k], settings_, stats, k);
    for (size_t k : im.compiled.culled) stats.culled.push_back(im.pass_infos[k].name);
    if (im.options.timer_queries) {
        for (size_t k = 0; k < stats.passes.size(); ++k) {
            if (stats.passes[k].skipped) continue;
            GLuint64 begin = 0, end = 0;
            glGetQueryObjectui64v(im.queries[2 * k], GL_QUERY_RESULT, &begin);
            glGetQueryObjectui64v(im.queries[2 * k + 1], GL_QUERY_RESULT, &end);
            stats.passes[k].gpu_ms = end > begin ? static_cast<double>(end - begin) * 1e-6 : 0.0;
        }
    }
    stats.transient_bytes = im.pool.allocated_bytes();
    stats.cpu_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return stats;
}

image::Image Host::read_resource(const std::string &resource) const {
    const auto &im = *impl_;
    const uint32_t texture = im.texture_of(resource);
    auto it = im.resources.find(resource);
    if (!texture || it == im.resources.end())
        throw std::runtime_error("resource '" + resource + "' holds no image: it is not written by any "
                                 "live pass of the last frame; render it as the output or make it persistent");
    const auto key = im.key_of(it->second, settings_);
    image::Image image;
    image.width = key.width;
    image.height = key.height;
    const size_t texels = static_cast<size_t>(key.width) * key.height;
    image.pixels.resize(texels * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    if (is_depth(key.format)) {
        std::vector<float> depth(texels);
        glGetTextureImage(texture, 0, GL_DEPTH_COMPONENT, GL_FLOAT, static_cast<GLsizei>(depth.size() * 4), depth.data());
        for (size_t k = 0; k < texels; ++k) {
            image.pixels[4 * k] = image.pixels[4 * k + 1] = image.pixels[4 * k + 2] = depth[k];
            image.pixels[4 * k + 3] = 1.0f;
        }
    } else {
        glGetTextureImage(texture, 0, GL_RGBA, GL_FLOAT, static_cast<GLsizei>(image.pixels.size() * 4),
                          image.pixels.data());
    }
    // GL stores the bottom row first.
    const size_t row = static_cast<size_t>(key.width) * 4;
    for (uint32_t y = 0; y < key.height / 2; ++y)
        std::swap_ranges(image.pixels.begin() + y * row, image.pixels.begin() + (y + 1) * row,
                         image.pixels.begin() + (key.height - 1 - y) * row);
    return image;
}

const graph::CompiledGraph &Host::compiled_graph() const { return impl_->compiled; }
const std::vector<graph::PassInfo> &Host::pass_infos() const { return impl_->pass_infos; }

// ---------------------------------------------------------------------------------------------
// For the viewer

std::vector<std::string> Host::panel_titles(const std::string &plugin) const {
    std::vector<std::string> out;
    for (const auto &p : impl_->require(plugin).panels) out.push_back(p.title);
    return out;
}

void Host::draw_panel(const std::string &plugin, size_t index, const atoll_widgets &widgets) {
    atoll_host &p = impl_->require(plugin);
    if (index >= p.panels.size())
        throw ParamError("plugin '" + p.short_name + "' has no panel " + std::to_string(index) +
                         " (it registered " + std::to_string(p.panels.size()) + ")");
    const auto &panel = p.panels[index];
    LedgerScope scope(&p.ledger);
    panel.desc.draw(panel.desc.user, &widgets);
}

uint32_t Host::output_texture() const { return impl_->texture_of(settings_.output); }

std::filesystem::path Host::library_path(const std::string &plugin) const {
    return impl_->require(plugin).library->path();
}

std::vector<std::filesystem::path> Host::shader_files(const std::string &plugin) const {
    std::vector<std::filesystem::path> out;
    for (const auto &build : impl_->require(plugin).shader_builds)
        for (const auto &stage : build)
            if (std::find(out.begin(), out.end(), stage.file) == out.end()) out.push_back(stage.file);
    return out;
}

std::vector<std::filesystem::path> Host::shader_dirs() const { return impl_->shader_dirs(); }

std::string Host::check_shaders(const std::string &plugin) const {
    std::string errors;
    for (const auto &build : impl_->require(plugin).shader_builds) {
        std::string log_text;
        if (const GLuint p = gl::build_program(build, impl_->shader_dirs(), log_text)) glDeleteProgram(p);
        else errors += log_text.empty() ? std::string("a program failed to link\n") : log_text;
    }
    return errors;
}

} // namespace atl::host

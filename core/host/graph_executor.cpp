// Frame graph execution: resources sized and created, the graph compiled when something it
// depends on changed, and each live pass run (once per instance) with its framebuffer, its
// cache check and its timing.
#include "host/host_impl.hpp"
#include "host/gl_state.hpp"
#include "graph/resource_names.hpp"

#include "gl/gl_context.hpp"
#include "host/camera.hpp"
#include "util/log.hpp"

#include <algorithm>
#include <set>
#include <chrono>
#include <cmath>
#include <cstring>

namespace atl::host {
namespace {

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

bool is_depth(atoll_format f) { return f == ATOLL_FORMAT_DEPTH32F || f == ATOLL_FORMAT_DEPTH24_STENCIL8; }

GLint gl_limit(GLenum what) {
    GLint v = 0;
    glGetIntegerv(what, &v);
    return v;
}

// Sizes the GL would refuse (with a GL error and an incomplete framebuffer) are refused here,
// naming the resource, its owner and the limit.
void check_limits(const graph::ResourceInfo &r, const graph::TextureKey &key, const std::string &owner) {
    auto refuse = [&](const std::string &what, uint64_t value, const char *limit, GLint max) {
        throw std::runtime_error("resource '" + r.name + "' of " + owner + ": " + what + " " + std::to_string(value) +
                                 " exceeds this GL's " + limit + " (" + std::to_string(max) +
                                 "); lower the parameters it is sized from");
    };
    if (r.format == ATOLL_FORMAT_BUFFER) {
        const GLint max = gl_limit(GL_MAX_SHADER_STORAGE_BLOCK_SIZE);
        if (max > 0 && key.width > static_cast<uint32_t>(max))
            refuse("size in bytes", key.width, "GL_MAX_SHADER_STORAGE_BLOCK_SIZE", max);
        return;
    }
    const GLint max_size = gl_limit(key.cube ? GL_MAX_CUBE_MAP_TEXTURE_SIZE : GL_MAX_TEXTURE_SIZE);
    if (key.width > static_cast<uint32_t>(max_size) || key.height > static_cast<uint32_t>(max_size))
        refuse("size", std::max(key.width, key.height),
               key.cube ? "GL_MAX_CUBE_MAP_TEXTURE_SIZE" : "GL_MAX_TEXTURE_SIZE", max_size);
    const GLint max_layers = gl_limit(GL_MAX_ARRAY_TEXTURE_LAYERS);
    if (key.layers > static_cast<uint32_t>(max_layers))
        refuse("layer count", key.layers, "GL_MAX_ARRAY_TEXTURE_LAYERS", max_layers);
}

std::string instance_label(const atoll_host::Pass &pass, uint32_t instance) {
    const char *label = pass.desc.instance_name ? pass.desc.instance_name(pass.desc.user, instance) : nullptr;
    return pass.info.name + "[" + (label ? std::string(label) : std::to_string(instance)) + "]";
}

} // namespace

uint32_t GlTextureAllocator::create(const graph::TextureKey &key) {
    GLuint t = 0;
    const auto w = static_cast<GLsizei>(key.width), h = static_cast<GLsizei>(key.height);
    if (key.cube) {
        GLsizei levels = 1;
        while ((w >> levels) > 0) ++levels;
        glCreateTextures(GL_TEXTURE_CUBE_MAP, 1, &t);
        glTextureStorage2D(t, levels, internal_format(key.format), w, h);
        glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
        glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTextureParameteri(t, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTextureParameteri(t, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        glTextureParameteri(t, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
        return t;
    }
    if (key.layers > 0) {
        glCreateTextures(GL_TEXTURE_2D_ARRAY, 1, &t);
        glTextureStorage3D(t, 1, internal_format(key.format), w, h, static_cast<GLsizei>(key.layers));
    } else {
        glCreateTextures(GL_TEXTURE_2D, 1, &t);
        glTextureStorage2D(t, 1, internal_format(key.format), w, h);
    }
    glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(t, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(t, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    return t;
}

graph::TextureKey Engine::Impl::key_of(const graph::ResourceInfo &r, const RenderSettings &s) const {
    return graph::texture_key(r, s.width, s.height);
}

uint32_t Engine::Impl::texture_of(const std::string &name) const {
    if (auto it = frame_textures.find(name); it != frame_textures.end()) return it->second;
    if (auto it = persistent_textures.find(name); it != persistent_textures.end()) return it->second;
    return 0;
}

bool Engine::Impl::is_written(const std::string &name) const {
    for (const auto &p : pass_infos)
        if (std::find(p.writes.begin(), p.writes.end(), name) != p.writes.end()) return true;
    return false;
}

uint32_t Engine::Impl::buffer_of(const graph::ResourceInfo &r) {
    GLuint &b = buffers[r.name];
    if (!b) {
        glCreateBuffers(1, &b);
        glNamedBufferStorage(b, r.width, nullptr, GL_DYNAMIC_STORAGE_BIT);
    }
    return b;
}

void Engine::Impl::release_last_use(const graph::CompiledPass &cp) {
    for (const auto &name : cp.last_use) {
        pool.release(frame_textures.at(name));
        frame_textures.erase(name);
    }
}

void Engine::Impl::release_graph_objects() {
    for (auto &[_, fbo] : framebuffers) glDeleteFramebuffers(1, &fbo);
    framebuffers.clear();
    for (auto &[_, t] : frame_textures) pool.release(t);
    frame_textures.clear();
    pool.clear();
}

// A persistent resource re-created at a new size starts empty: every pass writing it runs again.
void Engine::Impl::release_persistent(const std::string &name) {
    for (auto *objects : {&persistent_textures, &buffers}) {
        auto it = objects->find(name);
        if (it == objects->end()) continue;
        if (objects == &buffers) glDeleteBuffers(1, &it->second);
        else glDeleteTextures(1, &it->second);
        objects->erase(it);
    }
    // Framebuffers are keyed by texture names, which GL may hand out again.
    for (auto &[_, fbo] : framebuffers) glDeleteFramebuffers(1, &fbo);
    framebuffers.clear();
    for (auto &p : plugins)
        for (auto &pass : p->passes)
            if (std::find(pass.info.writes.begin(), pass.info.writes.end(), name) != pass.info.writes.end())
                pass.caches.clear();
}

void Engine::Impl::update_resource_sizes() {
    for (auto &p : plugins) {
        if (!p->enabled) continue;
        for (auto &r : p->resources) {
            if (!r.get_size) continue;
            uint32_t size[3] = {0, 0, 0};
            uint32_t answered;
            {
                LedgerScope scope(&p->ledger);
                p->last_error.clear();
                answered = r.get_size(r.user, size);
            }
            if (answered == ATOLL_SIZE_FAILED)
                throw std::runtime_error("resource '" + r.info.name + "' of " + p->label() +
                                         " cannot be sized for this frame: " +
                                         (p->last_error.empty() ? "it logged no message" : p->last_error));
            if (!answered) continue;
            graph::ResourceInfo next = r.info;
            next.width = size[0];
            next.height = r.info.format == ATOLL_FORMAT_BUFFER ? 0 : size[1];
            if (r.info.layers > 0) next.layers = std::max(1u, size[2]);
            else if (size[2] > 1)
                throw std::runtime_error("resource '" + r.info.name + "' of " + p->label() + ": get_size asked for " +
                                         std::to_string(size[2]) +
                                         " layers, but it was declared as a 2D texture; "
                                         "declare it with layers >= 1");
            if (next.cube && next.width != next.height)
                throw std::runtime_error("resource '" + r.info.name + "' of " + p->label() + ": get_size answered " +
                                         std::to_string(next.width) + "x" + std::to_string(next.height) +
                                         " for a cube map; answer width == height");
            if (next.width == 0 || (next.format != ATOLL_FORMAT_BUFFER && next.height == 0))
                throw std::runtime_error("resource '" + r.info.name + "' of " + p->label() +
                                         ": get_size answered a zero size; answer 0 to keep the declared size");
            if (next.width == r.info.width && next.height == r.info.height && next.layers == r.info.layers) continue;
            check_limits(next, {next.format, next.width, std::max(1u, next.height), next.layers, next.cube},
                         p->label());
            r.info = next;
            release_persistent(r.info.name);
            dirty = true;
        }
    }
}

namespace {
// The post-processing chain (docs/writing-a-plugin.md): without an explicit output the frame
// shows the last stage some pass produces, so adding a tone mapper or a depth of field to a
// scene needs no output setting, and a scene without them reads scene.color as before.
std::string chain_output(const std::vector<graph::PassInfo> &passes) {
    for (const char *stage : k_output_chain)
        for (const auto &p : passes)
            if (std::find(p.writes.begin(), p.writes.end(), stage) != p.writes.end()) return stage;
    return k_output_chain[std::size(k_output_chain) - 1];
}
} // namespace

void Engine::Impl::compile_graph(const RenderSettings &s) {
    if (s.width != compiled_width || s.height != compiled_height) {
        release_graph_objects();
        for (auto &[_, t] : persistent_textures) glDeleteTextures(1, &t);
        persistent_textures.clear();
        for (auto &p : plugins)
            for (auto &pass : p->passes) pass.caches.clear();
    }
    pass_infos.clear();
    pass_refs.clear();
    resources.clear();
    resources["scene.color"] = {"scene.color", ATOLL_FORMAT_RGBA16F, 0, 0, 1.0f, false};
    resources["scene.depth"] = {"scene.depth", ATOLL_FORMAT_DEPTH32F, 0, 0, 1.0f, false};
    for (const auto &p : plugins) {
        for (const auto &r : p->resources) {
            resources[r.info.name] = r.info;
            if (p->enabled && r.info.format != ATOLL_FORMAT_BUFFER) check_limits(r.info, key_of(r.info, s), p->label());
        }
        if (!p->enabled) continue;
        for (size_t k = 0; k < p->passes.size(); ++k) {
            auto &pass = p->passes[k];
            pass.active = pass.wanted;
            if (!pass.active) continue;
            pass_infos.push_back(pass.info);
            pass_refs.emplace_back(p.get(), k);
        }
    }
    std::vector<graph::ResourceInfo> list;
    std::set<std::string> declared;
    for (const auto &[name, r] : resources) {
        list.push_back(r);
        declared.insert(name);
    }
    // A misspelt optional read would only be absent: say so (once), or fail when strict. A
    // misspelt read or write fails in compile() below; its message gains the nearest names here.
    for (const auto &unknown : graph::unknown_names(pass_infos, declared)) {
        const std::string message = unknown.message();
        if (!unknown.optional) throw graph::GraphError(message);
        if (options.strict_resource_names) throw graph::GraphError(message + " (an error with --strict)");
        if (warned_names.insert(message).second) log::warning(message);
    }
    resolved_output = s.output.empty() ? chain_output(pass_infos) : s.output;
    compiled = graph::compile(pass_infos, list, {resolved_output});
    compiled_width = s.width;
    compiled_height = s.height;
    compiled_output = s.output;
    dirty = false;
}

void Engine::Impl::run_pass(const graph::CompiledPass &cp, const RenderSettings &s, FrameStats &stats) {
    auto [owner, index] = pass_refs[cp.pass];
    auto &pass = owner->passes[index];
    for (const auto &name : cp.first_use) frame_textures[name] = pool.acquire(key_of(resources.at(name), s));
    const uint32_t n = pass.instances;
    if (pass.caches.size() != n) pass.caches.resize(n);
    for (uint32_t i = 0; i < n; ++i) run_instance(*owner, pass, cp, s, i, stats);
    release_last_use(cp);
}

void Engine::Impl::run_instance(atoll_host &owner, atoll_host::Pass &pass, const graph::CompiledPass &cp,
                                const RenderSettings &s, uint32_t instance, FrameStats &stats) {
    PassTiming timing;
    timing.name = pass.desc.instance_count ? instance_label(pass, instance) : pass.info.name;
    timing.plugin = owner.id;

    std::vector<uint32_t> colors, at_layer; // at_layer: textures attached at layer `instance`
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
        if (r.cube) continue; // rendered face by face by the pass itself, not attached
        if (r.layers > 0 && pass.desc.instance_count) {
            if (instance >= r.layers)
                throw std::runtime_error("pass '" + timing.name + "' of " + owner.label() + " is instance " +
                                         std::to_string(instance) + " and writes layer " + std::to_string(instance) +
                                         " of '" + r.name + "', which has " + std::to_string(r.layers) +
                                         " layers; size the resource from the same count as instance_count");
            at_layer.push_back(texture_of(r.name));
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
    e.c.services = &k_pass_services;
    e.c.instance = instance;
    e.impl = this;
    e.index = cp.pass;
    // A copy per pass: a pass that wrote through the pointer could not move the next one's camera.
    atoll_camera camera = frame_camera;
    e.c.camera = &camera;

    // A persistent output whose inputs did not change is not rendered again.
    auto &cache = pass.caches[instance];
    if (writes_persistent && pass.desc.depends_hash && cache.has_run) {
        LedgerScope scope(&owner.ledger);
        if (pass.desc.depends_hash(pass.desc.user, &e.c) == cache.hash) {
            timing.skipped = true;
            stats.passes.push_back(timing);
            return;
        }
    }

    // A pass that writes only buffers (or binds its own targets) gets no framebuffer.
    if (!(pass.desc.flags & ATOLL_PASS_NO_FRAMEBUFFER) && (!colors.empty() || depth)) {
        std::vector<uint32_t> attachments = colors;
        attachments.push_back(depth);
        attachments.push_back(at_layer.empty() ? 0 : instance + 1); // which layer, 0 = all of them
        GLuint &fbo = framebuffers[attachments];
        if (!fbo) {
            glCreateFramebuffers(1, &fbo);
            auto attach = [&](GLenum point, uint32_t texture) {
                // A 2D texture beside the array is attached whole: a layer of it is a GL error.
                if (std::find(at_layer.begin(), at_layer.end(), texture) != at_layer.end())
                    glNamedFramebufferTextureLayer(fbo, point, texture, 0, static_cast<GLint>(instance));
                else glNamedFramebufferTexture(fbo, point, texture, 0);
            };
            std::vector<GLenum> buffers;
            for (size_t k = 0; k < colors.size(); ++k) {
                attach(GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(k), colors[k]);
                buffers.push_back(GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(k));
            }
            if (depth) attach(GL_DEPTH_ATTACHMENT, depth);
            if (buffers.empty()) glNamedFramebufferDrawBuffer(fbo, GL_NONE);
            else glNamedFramebufferDrawBuffers(fbo, static_cast<GLsizei>(buffers.size()), buffers.data());
            const GLenum fb_status = glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER);
            if (fb_status != GL_FRAMEBUFFER_COMPLETE)
                throw std::runtime_error("pass '" + timing.name +
                                         "': its written resources do not form a "
                                         "complete framebuffer (GL status " +
                                         std::to_string(fb_status) +
                                         "); its colour and depth resources must share one size");
        }
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        e.c.framebuffer = fbo;
        glViewport(0, 0, static_cast<GLsizei>(target.width), static_cast<GLsizei>(target.height));
    }

    // GL errors are pinned on the pass that raised them; any raised earlier (the host's own
    // calls, a plugin's init or parameter code) are reported as such, not as this pass's.
    if (const std::string earlier = gl::take_errors(); !earlier.empty())
        throw std::runtime_error("GL error raised outside any pass, before pass '" + timing.name + "': " + earlier);
    const size_t slot = stats.passes.size();
    glPushDebugGroup(GL_DEBUG_SOURCE_APPLICATION, 0, -1, timing.name.c_str());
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
    // The polygon mode is the host's: lines for scene geometry in the wireframe view, else fill.
    glPolygonMode(GL_FRONT_AND_BACK, s.wireframe && (pass.desc.flags & ATOLL_PASS_GEOMETRY) ? GL_LINE : GL_FILL);
    const bool check_state = gl_state_checks_enabled();
    const GlState state_before = check_state ? GlState::capture() : GlState{};
    drawable_state_leak.clear();
    const auto start = std::chrono::steady_clock::now();
    atoll_status status;
    owner.last_error.clear();
    {
        LedgerScope scope(&owner.ledger);
        owner.in_pass = options.keep_going; // then a failure is logged once, by the code below
        status = pass.desc.execute(pass.desc.user, &e.c);
        owner.in_pass = false;
    }
    timing.cpu_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (options.sync_passes) {
        glFinish();
        timing.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    }
    if (options.timer_queries) glQueryCounter(queries[2 * slot + 1], GL_TIMESTAMP);
    glPopDebugGroup();
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    const std::string gl_errors = gl::take_errors();
    if (options.keep_going && status == ATOLL_OK && !owner.last_error.empty()) // held back, yet the pass went on
        log::error(owner.id + ": " + owner.last_error);
    if (status != ATOLL_OK && options.keep_going && gl_errors.empty()) {
        const std::string message = owner.last_error.empty() ? "it logged no message" : owner.last_error;
        std::string &said = failing_passes[timing.name];
        if (said != message)
            log::error("pass '" + timing.name + "' of plugin '" + owner.id +
                       "' failed; the rest of the frame "
                       "renders without it: " +
                       message);
        said = message;
        stats.failures.push_back({timing.name, owner.id, message});
        stats.passes.push_back(timing);
        // A pass that gave up part-way may not have restored what it changed; the next pass
        // still starts from the state the contract promises.
        if (check_state) apply_baseline_state();
        return;
    }
    failing_passes.erase(timing.name);
    if (status != ATOLL_OK)
        throw std::runtime_error("pass '" + timing.name + "' of plugin '" + owner.id + "' failed (status " +
                                 std::to_string(status) +
                                 "): " + (owner.last_error.empty() ? "it logged no message" : owner.last_error) +
                                 (gl_errors.empty() ? "" : "; it also raised GL errors: " + gl_errors));
    if (!gl_errors.empty())
        throw std::runtime_error("pass '" + timing.name + "' of plugin '" + owner.id +
                                 "' raised a GL error: " + gl_errors + "; fix the GL call this names");
    if (!drawable_state_leak.empty()) throw std::runtime_error("in pass '" + timing.name + "': " + drawable_state_leak);
    if (check_state)
        if (const std::string leaked = describe_changes(state_before, GlState::capture()); !leaked.empty())
            throw std::runtime_error("pass '" + timing.name + "' of plugin '" + owner.id +
                                     "' did not leave the GL state as it found it: " + leaked +
                                     "; restore what the pass changes before it returns (docs/writing-a-plugin.md, "
                                     "GL state)");
    if (writes_persistent && pass.desc.depends_hash) {
        LedgerScope scope(&owner.ledger);
        cache.hash = pass.desc.depends_hash(pass.desc.user, &e.c);
        cache.has_run = true;
    }
    stats.passes.push_back(timing);
}

FrameStats Engine::render_frame(double time, uint64_t frame) {
    const auto start = std::chrono::steady_clock::now();
    FrameStats stats;
    auto &im = *impl_;
    im.update_resource_sizes();
    // A pass that switched itself on or off (enabled, instance_count) changes the graph.
    for (auto &p : im.plugins) {
        if (!p->enabled) continue;
        for (auto &pass : p->passes) {
            LedgerScope scope(&p->ledger); // enabled() may create GL objects (a file loaded on first use)
            pass.poll();
            if (pass.wanted != pass.active) im.dirty = true;
        }
    }
    if (im.dirty || settings_.width != im.compiled_width || settings_.height != im.compiled_height ||
        settings_.output != im.compiled_output)
        im.compile_graph(settings_);
    // Last frame's outputs go back to the pool now that nobody will read them.
    for (auto &[_, t] : im.frame_textures) im.pool.release(t);
    im.frame_textures.clear();
    im.time = time;
    im.frame = frame;
    im.frame_camera = make_camera(camera_at(settings_.camera, time), settings_.width, settings_.height);
    apply_baseline_state();
    for (const auto &cp : im.compiled.order) im.run_pass(cp, settings_, stats);
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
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

image::Image Engine::read_resource(const std::string &name, uint32_t layer) const {
    const auto &im = *impl_;
    const std::string &resource = name.empty() ? im.resolved_output : name;
    const uint32_t texture = im.texture_of(resource);
    auto it = im.resources.find(resource);
    if (!texture || it == im.resources.end())
        throw std::runtime_error("resource '" + resource +
                                 "' holds no image: it is not written by any "
                                 "live pass of the last frame; render it as the output or make it persistent");
    const auto key = im.key_of(it->second, settings_);
    const uint32_t layers = key.cube ? 6 : std::max(1u, key.layers); // a cube's faces, level 0
    if (layer >= layers)
        throw std::runtime_error("resource '" + resource + "' has " + std::to_string(layers) + " layer(s), no layer " +
                                 std::to_string(layer));
    const auto w = static_cast<GLsizei>(key.width), h = static_cast<GLsizei>(key.height);
    const auto z = static_cast<GLint>(layer);
    image::Image image;
    image.width = key.width;
    image.height = key.height;
    image.display_encoded = resource == k_display_output;
    const size_t texels = static_cast<size_t>(key.width) * key.height;
    image.pixels.resize(texels * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    if (is_depth(key.format)) {
        std::vector<float> depth(texels);
        glGetTextureSubImage(texture, 0, 0, 0, z, w, h, 1, GL_DEPTH_COMPONENT, GL_FLOAT,
                             static_cast<GLsizei>(depth.size() * 4), depth.data());
        for (size_t k = 0; k < texels; ++k) {
            image.pixels[4 * k] = image.pixels[4 * k + 1] = image.pixels[4 * k + 2] = depth[k];
            image.pixels[4 * k + 3] = 1.0f;
        }
    } else {
        glGetTextureSubImage(texture, 0, 0, 0, z, w, h, 1, GL_RGBA, GL_FLOAT,
                             static_cast<GLsizei>(image.pixels.size() * 4), image.pixels.data());
    }
    // GL stores the bottom row first.
    const size_t row = static_cast<size_t>(key.width) * 4;
    for (uint32_t y = 0; y < key.height / 2; ++y)
        std::swap_ranges(image.pixels.begin() + y * row, image.pixels.begin() + (y + 1) * row,
                         image.pixels.begin() + (key.height - 1 - y) * row);
    return image;
}

const graph::CompiledGraph &Engine::compiled_graph() const { return impl_->compiled; }
const std::vector<graph::PassInfo> &Engine::pass_infos() const { return impl_->pass_infos; }

std::vector<graph::PassInfo> Engine::registered_passes() const {
    std::vector<graph::PassInfo> out;
    for (const auto &p : impl_->plugins)
        for (const auto &pass : p->passes) out.push_back(pass.info);
    return out;
}
std::vector<graph::ResourceInfo> Engine::resource_infos() const {
    std::vector<graph::ResourceInfo> list;
    for (const auto &[_, r] : impl_->resources) list.push_back(r);
    return list;
}

} // namespace atl::host

// The host's private state, shared by its files: the record of each loaded plugin (what the
// plugin registered and what the scene set), and Engine::Impl (the plugins, the compiled graph
// and its GL objects). host.cpp loads plugins and serves the public API, scene_application.cpp
// applies scenes, suites.cpp serves the C suites, graph_executor.cpp runs the frame graph.
#pragma once

#include "gl/program_cache.hpp"

#include "gl/shader_program.hpp"
#include "graph/frame_graph.hpp"
#include "host/gl_tracking.hpp"
#include "host/host.hpp"
#include "params/param_store.hpp"

#include <glad/gl.h>

#include <map>
#include <set>
#include <memory>
#include <string>
#include <vector>

// The host's record of one loaded plugin; plugins hold it as an opaque atoll_host*.
struct atoll_host {
    atl::host::Engine::Impl *impl = nullptr;
    std::unique_ptr<atl::plugin::Library> library;
    std::string id, short_name, resource_dir;
    void *user = nullptr;
    bool in_init = false;
    bool in_pass = false; // keep_going: errors it logs now are its pass's, reported once by the executor
    bool enabled = true;
    std::vector<std::string> init_errors; // what the plugin logged while its init ran
    std::string last_error;               // its latest error message, for a failed call's exception
    atl::host::GlLedger ledger;

    atl::params::Schema schema;
    atl::params::ParamValues values;
    uint64_t generation = 1;                                     // atoll.params' generation: parameters and entities
    std::vector<std::unique_ptr<atl::params::EntityKind>> kinds; // stable addresses

    struct Resource {
        atl::graph::ResourceInfo info; // the size it has now (get_size's last answer)
        uint32_t (*get_size)(void *, uint32_t[3]) = nullptr;
        void *user = nullptr;
    };
    std::vector<Resource> resources;
    struct Pass {
        atl::graph::PassInfo info;
        atoll_pass_desc desc; // name/reads/writes pointers are not kept: see info
        struct Cache {
            uint64_t hash = 0;
            bool has_run = false;
        };
        std::vector<Cache> caches; // one per instance
        // Asked of the plugin once a frame, before the graph is compiled, so the graph and the
        // runs of one frame agree: instance_count's answer (1 without it), and whether the pass
        // takes part (enabled() and at least one instance).
        uint32_t instances = 1;
        bool wanted = true;
        bool active = true; // `wanted` at the last graph compile
        void poll() {
            instances = desc.instance_count ? desc.instance_count(desc.user) : 1u;
            wanted = instances > 0 && (!desc.enabled || desc.enabled(desc.user) != 0);
        }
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
    std::vector<std::vector<atl::gl::StageSource>> shader_builds; // for Engine::check_shaders

    std::string label() const { return "plugin '" + id + "'"; }
    // The kind by its 1-based id, or by name (ParamError listing the kinds).
    atl::params::EntityKind *kind(atoll_entity_kind id) const {
        return id >= 1 && id <= kinds.size() ? kinds[id - 1].get() : nullptr;
    }
    atl::params::EntityKind &require_kind(const std::string &name) const;
    // After any change of a parameter or an entity: caches keyed on atoll.params' generation see it.
    void changed() { generation = atl::params::next_generation(); }
};

namespace atl::host {

// The pass context a plugin sees is the first member, so services can find the rest.
struct ExecContext {
    atoll_pass_context c;
    Engine::Impl *impl;
    size_t index; // into pass_infos
};

extern const atoll_pass_services k_pass_services;
const void *get_suite(const char *name, uint32_t version);
void core_log(atoll_host *h, atoll_log_level level, const char *message);

class GlTextureAllocator final : public graph::TextureAllocator {
public:
    uint32_t create(const graph::TextureKey &key) override;
    void destroy(uint32_t texture) override { glDeleteTextures(1, &texture); }
};

struct Engine::Impl {
    HostOptions options;
    Engine *self = nullptr;
    gl::ProgramCache program_cache{{}};               // from options.program_cache_dir (Engine::Engine)
    std::vector<std::unique_ptr<atoll_host>> plugins; // load order
    // Root of its plugins' "scene:" paths: the folder of the scene file this host applied last;
    // empty until one is (a scene built in memory has no folder).
    std::filesystem::path scene_folder;

    // Graph state
    bool dirty = true;
    // The first GL state leak of a drawable during the running pass (gl_state.hpp); the pass
    // fails with it once its execute returns.
    std::string drawable_state_leak;
    std::set<std::string> warned_names; // unknown optional reads already logged
    std::vector<graph::PassInfo> pass_infos;
    std::vector<std::pair<atoll_host *, size_t>> pass_refs; // parallel to pass_infos
    std::map<std::string, graph::ResourceInfo> resources;
    graph::CompiledGraph compiled;
    GlTextureAllocator allocator;
    graph::TexturePool pool{allocator};
    std::map<std::string, std::string> failing_passes;   // keep_going: pass -> what it last said, logged once
    std::map<std::string, uint32_t> frame_textures;      // transient, this frame
    std::map<std::string, uint32_t> persistent_textures; // kept across frames
    std::map<std::string, uint32_t> buffers;             // ATOLL_FORMAT_BUFFER resources
    std::map<std::vector<uint32_t>, GLuint> framebuffers;
    std::vector<GLuint> queries;
    uint32_t compiled_width = 0, compiled_height = 0;
    std::string compiled_output; // RenderSettings::output as asked ("" = the chain's choice)
    std::string resolved_output; // the resource the frame's image is read from
    double time = 0;
    uint64_t frame = 0;
    atoll_camera frame_camera{}; // the camera at this frame's time (its path's pose), once a frame

    atoll_host *find(const std::string &name) const;
    atoll_host &require(const std::string &name) const;
    std::vector<std::filesystem::path> shader_dirs() const;

    // Loading (host.cpp)
    void load_recursive(const std::string &id, std::vector<std::string> &stack,
                        const std::vector<std::filesystem::path> &dirs);
    atoll_host &adopt(std::unique_ptr<plugin::Library> lib);
    const plugin::PluginDescription &load_opened(std::unique_ptr<plugin::Library> lib); // its depends loaded
    void initialise(atoll_host &p);
    void unload(atoll_host &p);

    // Execution (graph_executor.cpp)
    void update_resource_sizes();
    void compile_graph(const RenderSettings &settings);
    graph::TextureKey key_of(const graph::ResourceInfo &r, const RenderSettings &s) const;
    uint32_t texture_of(const std::string &name) const;
    bool is_written(const std::string &name) const;
    uint32_t buffer_of(const graph::ResourceInfo &r);
    void run_pass(const graph::CompiledPass &cp, const RenderSettings &s, FrameStats &stats);
    void run_instance(atoll_host &owner, atoll_host::Pass &pass, const graph::CompiledPass &cp, const RenderSettings &s,
                      uint32_t instance, FrameStats &stats);
    void release_graph_objects();
    void release_persistent(const std::string &name);
    void release_last_use(const graph::CompiledPass &cp);
};

} // namespace atl::host

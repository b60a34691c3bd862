// The host: loads the plugins a scene names, owns their parameters, resources, passes and
// drawables, compiles the frame graph and executes it on the current GL context.
#pragma once

#include "graph/frame_graph.hpp"
#include "image/image.hpp"
#include "params/param_store.hpp"
#include "plugin/plugin_library.hpp"
#include "scene/scene_file.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace atl::host {

struct HostOptions {
    plugin::SearchOptions search;
    plugin::AbiRange abi;
    std::vector<std::filesystem::path> shader_dirs; // shared GLSL library; empty = install dir
    bool timer_queries = true;                      // per-pass GPU time
    // glFinish before and after each pass, timed on the wall clock (PassTiming::wall_ms): honest
    // where timestamp queries bill one pass's work to another (llvmpipe), at the cost of the
    // overlap between passes.
    bool sync_passes = false;
    // Where linked programs are kept between processes (gl/program_cache.hpp); empty: nowhere,
    // every program is compiled (tests, which must not depend on what ran before them).
    std::filesystem::path program_cache_dir;
    // A pass's optional read of a resource no loaded plugin declares and that is not well known
    // (graph/resource_names.hpp) fails the graph instead of being a warning (--strict).
    bool strict_resource_names = false;
    // A pass whose execute fails (a plugin's error status: a model with no file) is left as it
    // got, reported in FrameStats::failures and logged once, and the rest of the frame renders.
    // Off: such a pass fails the frame (render_frame throws). GL errors fail the frame either way.
    bool keep_going = false;
    // What an image a scene names (a heightmap, a model's texture) may declare: the image
    // service refuses a larger one from its header, before a pixel is read (--max-image-pixels).
    // The service is the process's: the Engine made last sets the limits for all.
    image::ReadLimits image_limits;
};

struct PassTiming {
    std::string name;
    std::string plugin;
    double gpu_ms = 0;    // from GL_TIME_ELAPSED; 0 when timer queries are off
    double cpu_ms = 0;    // wall time of the execute call
    double wall_ms = 0;   // execute call to GPU drained; 0 unless HostOptions::sync_passes
    bool skipped = false; // persistent output unchanged
};

// A pass that failed under HostOptions::keep_going: what it said. A plugin's message names the
// entity that could not be drawn ("models: model 'model 4' has no file").
struct PassFailure {
    std::string pass, plugin, message;
};

struct FrameStats {
    std::vector<PassTiming> passes;    // live passes, in execution order
    std::vector<PassFailure> failures; // HostOptions::keep_going: passes that failed this frame
    std::vector<std::string> culled;
    double cpu_ms = 0;            // whole frame on the CPU, graph compile included
    uint64_t transient_bytes = 0; // textures owned by the pool
};

// The post-processing chain, last stage first: without an explicit RenderSettings::output the
// frame's image is the first of these that a live pass writes. display.color holds values
// already sRGB-encoded for an 8-bit display (image::Image::display_encoded).
inline constexpr const char *k_output_chain[] = {"display.color", "post.color", "scene.color"};
inline constexpr const char *k_display_output = "display.color";

struct RenderSettings {
    uint32_t width = 1280, height = 720;
    std::string output; // the resource written to the image; "" = the chain's choice (k_output_chain)
    scene::Camera camera;
    bool wireframe = false; // passes flagged ATOLL_PASS_GEOMETRY draw with GL_LINE polygon mode
};

// The core's side of hosting: one per render (a viewer, a CLI run, a test). Not atl::Host, the
// SDK facade a plugin calls, nor atoll_host, the C ABI's handle of one loaded plugin (the record
// Impl keeps for it).
class Engine {
public:
    explicit Engine(HostOptions options = {});
    ~Engine(); // unloads every plugin in reverse load order; needs the GL context still current
    Engine(const Engine &) = delete;
    Engine &operator=(const Engine &) = delete;

    // Loads the named plugins (ids or short names) and their dependencies, dependencies first.
    // Plugins already loaded are kept. Throws plugin::LoadError.
    void load_plugins(const std::vector<std::string> &names);
    // Loads one library by path, bypassing the search folders (test hosts, check tools).
    const plugin::PluginDescription &load_file(const std::filesystem::path &file);
    // Loads a plugin linked into the calling program (the test host's canvas), as load_file.
    const plugin::PluginDescription &load_linked(const plugin::StaticPlugin &linked);
    void unload(const std::string &id); // releases every GL object the plugin left behind
    std::vector<const plugin::PluginDescription *> plugins() const;
    bool is_loaded(const std::string &id) const;

    // Loads the scene's plugins and applies its settings and parameters; throws SceneError
    // with the file position of the offending value.
    void apply_scene(const scene::Scene &scene);
    // "plugin.param=value" or "plugin.kind[entity].param=value"; throws params::ParamError
    // naming what exists.
    void apply_assignment(const std::string &assignment);
    // The scene's preset `name` ("presets" in the scene file); SceneError at the value's
    // position, or ParamError listing the presets when there is none of that name.
    void apply_preset(const scene::Scene &scene, const std::string &name);
    // "plugin.kind[entity]": adds the entity at its defaults (add) or removes it.
    void apply_entity_command(const std::string &reference, bool add);
    void set_parameter(const std::string &plugin, const std::string &param, const atoll_value &value);
    atoll_value parameter(const std::string &plugin, const std::string &param) const;
    // STRING parameters (the two above refuse them): ParamError naming what is wrong.
    void set_string_parameter(const std::string &plugin, const std::string &param, const std::string &text);
    std::string string_parameter(const std::string &plugin, const std::string &param) const;
    // Any type as its scene-file JSON (a STRING as its text): for saving and restoring values.
    nlohmann::ordered_json parameter_json(const std::string &plugin, const std::string &param) const;
    void set_parameter_json(const std::string &plugin, const std::string &param, const nlohmann::ordered_json &value);
    std::vector<const params::ParamDecl *> parameters(const std::string &plugin) const;

    // Entities of the plugin's kinds (atoll_entity_kind_desc), changed between frames. Each
    // throws params::ParamError naming the plugin, kind or entity, and what exists.
    std::vector<const params::EntityKind *> entity_kinds(const std::string &plugin) const;
    const params::EntityKind &entity_kind(const std::string &plugin, const std::string &kind) const;
    void add_entity(const std::string &plugin, const std::string &kind, const std::string &name);
    void duplicate_entity(const std::string &plugin, const std::string &kind, const std::string &name,
                          const std::string &copy);
    void remove_entity(const std::string &plugin, const std::string &kind, const std::string &name);
    void rename_entity(const std::string &plugin, const std::string &kind, const std::string &name,
                       const std::string &new_name);
    void set_entity_parameter_json(const std::string &plugin, const std::string &kind, const std::string &entity,
                                   const std::string &param, const nlohmann::ordered_json &value);
    nlohmann::ordered_json entity_parameter_json(const std::string &plugin, const std::string &kind,
                                                 const std::string &entity, const std::string &param) const;
    // Every entity of the plugin in the scene file's form ({"kind": [{"name": ..., ...}]}), and
    // back (kinds it omits are emptied): what plugin hot reload carries across.
    nlohmann::ordered_json entities_json(const std::string &plugin) const;
    void set_entities_json(const std::string &plugin, const nlohmann::ordered_json &entities);
    // The same for entities saved from another build of the plugin (hot reload): a kind or
    // parameter it no longer declares, or a value it now refuses, is left out instead of
    // failing the whole set, and named in the result ("lighting.spot_light[beach].gain: why").
    std::vector<std::string> set_entities_json_lenient(const std::string &plugin,
                                                       const nlohmann::ordered_json &entities);
    // The entity's name in the scene file saves merge into (params::Entity::loaded_name): moved
    // on after a save wrote the file, restored after hot reload re-created the entity.
    void set_entity_loaded_name(const std::string &plugin, const std::string &kind, const std::string &entity,
                                const std::string &loaded_name);

    void set_enabled(const std::string &plugin, bool enabled);
    bool enabled(const std::string &plugin) const;

    RenderSettings &settings() { return settings_; }
    const RenderSettings &settings() const { return settings_; }

    // Compiles the graph if anything changed, runs the live passes. Throws graph::GraphError
    // or std::runtime_error naming the pass that failed.
    FrameStats render_frame(double time, uint64_t frame);
    // The resource's contents after the last frame (one layer of a layered one), rows top to
    // bottom; depth goes to RGB. "" reads the frame's output (output_resource()).
    image::Image read_resource(const std::string &resource, uint32_t layer = 0) const;
    // The resource the last compiled frame shows: settings().output, or the chain's choice.
    const std::string &output_resource() const;
    const graph::CompiledGraph &compiled_graph() const;
    const std::vector<graph::PassInfo> &pass_infos() const;
    // Every pass the loaded plugins registered, enabled or not, before any graph is compiled.
    std::vector<graph::PassInfo> registered_passes() const;
    std::vector<graph::ResourceInfo> resource_infos() const; // of the last compiled graph

    // For the viewer: custom panels, the output texture, and what hot reload watches.
    std::vector<std::string> panel_titles(const std::string &plugin) const;
    // Runs the plugin's panel `index` with the host's widget table; GL objects it creates are
    // recorded against the plugin, as for every call into plugin code.
    void draw_panel(const std::string &plugin, size_t index, const atoll_widgets &widgets);
    // GL texture name of output_resource() after the last frame; 0 when no live pass wrote it.
    uint32_t output_texture() const;
    std::filesystem::path library_path(const std::string &plugin) const; // "" for static plugins
    // GL objects the plugin's code created and has not deleted yet, as the host tracks them to
    // release them at unload: what leak tests watch.
    size_t gl_object_count(const std::string &plugin) const;
    // Stage files of every program the plugin built (includes are not listed).
    std::vector<std::filesystem::path> shader_files(const std::string &plugin) const;
    std::vector<std::filesystem::path> shader_dirs() const; // the shared GLSL library
    // Builds every program the plugin built, from the files as they are now, and deletes the
    // results: "" when all build, else the compiler's "file:line: message" lines.
    std::string check_shaders(const std::string &plugin) const;

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
    RenderSettings settings_;
};

} // namespace atl::host

// The host's public API and plugin loading. Applying scenes is in scene_application.cpp, the C
// suites plugins call in suites.cpp, graph execution in graph_executor.cpp; the state they
// share is in host_impl.hpp.
#include "host/host_impl.hpp"
#include "host/image_suite.hpp"

#include "gl/gl_context.hpp"
#include "gl/shader_program.hpp"
#include "util/log.hpp"

#include <algorithm>
#include <cstring>

using atl::params::ParamError;
using atl::plugin::LoadError;
using atl::plugin::LoadErrorKind;

atl::params::EntityKind &atoll_host::require_kind(const std::string &name) const {
    for (const auto &k : kinds)
        if (k->name() == name) return *k;
    std::string known;
    for (const auto &k : kinds) known += (known.empty() ? "" : ", ") + k->name();
    throw ParamError("plugin '" + short_name + "' has no entity kind '" + name +
                     "'; its kinds: " + (known.empty() ? "none" : known));
}

namespace atl::host {

atoll_host *Engine::Impl::find(const std::string &name) const {
    const std::string id = plugin::resolve_id(name);
    for (const auto &p : plugins)
        if (p->id == id) return p.get();
    return nullptr;
}

atoll_host &Engine::Impl::require(const std::string &name) const {
    if (auto *p = find(name)) return *p;
    std::string loaded;
    for (const auto &p : plugins) loaded += (loaded.empty() ? "" : ", ") + p->short_name;
    throw ParamError("no plugin '" + name + "' is loaded (loaded: " + (loaded.empty() ? "none" : loaded) + ")");
}

std::vector<std::filesystem::path> Engine::Impl::shader_dirs() const {
    if (!options.shader_dirs.empty()) return options.shader_dirs;
    return {plugin::install_shader_dir()};
}

// ---------------------------------------------------------------------------------------------
// Loading

atoll_host &Engine::Impl::adopt(std::unique_ptr<plugin::Library> lib) {
    const auto &d = lib->description();
    for (const auto &p : plugins)
        if (p->id == d.id)
            throw LoadError(LoadErrorKind::duplicate_id, "plugin id '" + d.id + "' is declared by both " +
                                                             p->library->path().string() + " and " +
                                                             lib->path().string() + "; ids must be unique");
    auto record = std::make_unique<atoll_host>();
    record->impl = this;
    record->id = d.id;
    record->short_name = plugin::short_name(d.id);
    record->schema = params::Schema(record->short_name);
    record->resource_dir = (lib->path().parent_path() / d.id).string();
    record->library = std::move(lib);
    plugins.push_back(std::move(record));
    return *plugins.back();
}

void Engine::Impl::initialise(atoll_host &p) {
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
    const std::string message = p.label() + " (" + p.library->path().string() + ") failed to initialise (status " +
                                std::to_string(status) + ")" +
                                (why.empty() ? std::string(": it gave no reason") : ":" + why);
    p.ledger.release_all();
    auto it = std::find_if(plugins.begin(), plugins.end(), [&](const auto &q) { return q.get() == &p; });
    plugins.erase(it);
    throw LoadError(LoadErrorKind::init_failed, message);
}

void Engine::Impl::load_recursive(const std::string &id, std::vector<std::string> &stack,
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
        else lib = plugin::Library::open(plugin::find_library(id, dirs), get_suite, options.abi);
    } catch (const LoadError &e) {
        if (!stack.empty() && e.kind() == LoadErrorKind::not_found)
            throw LoadError(LoadErrorKind::missing_dependency, "plugin '" + stack.back() + "' depends on '" + id +
                                                                   "', which is not installed: " + e.what());
        throw;
    }
    if (lib->description().id != id)
        throw LoadError(LoadErrorKind::id_mismatch, lib->path().string() + " declares id '" + lib->description().id +
                                                        "' but its file name says '" + id + "'; rename the file to " +
                                                        plugin::library_file_name(lib->description().id));
    stack.push_back(id);
    for (const auto &dep : lib->description().depends) load_recursive(dep, stack, dirs);
    stack.pop_back();
    initialise(adopt(std::move(lib)));
}

void Engine::Impl::unload(atoll_host &p) {
    for (const auto &other : plugins)
        if (other.get() != &p)
            for (const auto &dep : other->library->description().depends)
                if (dep == p.id)
                    throw LoadError(LoadErrorKind::missing_dependency, "cannot unload plugin '" + p.id + "': plugin '" +
                                                                           other->id +
                                                                           "' depends on it; unload that first");
    if (p.library->info().shutdown) {
        LedgerScope scope(&p.ledger);
        p.library->info().shutdown(p.user);
    }
    if (size_t leaked = p.ledger.release_all())
        log::write(log::Level::debug,
                   p.id + ": released " + std::to_string(leaked) + " GL object(s) the plugin left behind");
    release_graph_objects();
    auto it = std::find_if(plugins.begin(), plugins.end(), [&](const auto &q) { return q.get() == &p; });
    plugins.erase(it); // closes the library last
    dirty = true;
}

// ---------------------------------------------------------------------------------------------
// Engine

Engine::Engine(HostOptions options) : impl_(std::make_unique<Impl>()) {
    impl_->options = std::move(options);
    impl_->self = this;
    impl_->program_cache = gl::ProgramCache(impl_->options.program_cache_dir);
    set_image_limits(impl_->options.image_limits);
}

Engine::~Engine() {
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
    if (!impl_->queries.empty()) glDeleteQueries(static_cast<GLsizei>(impl_->queries.size()), impl_->queries.data());
}

void Engine::load_plugins(const std::vector<std::string> &names) {
    const auto dirs = plugin::search_dirs(impl_->options.search);
    for (const auto &name : names) {
        std::vector<std::string> stack;
        impl_->load_recursive(plugin::resolve_id(name), stack, dirs);
    }
}

const plugin::PluginDescription &Engine::load_file(const std::filesystem::path &file) {
    return impl_->load_opened(plugin::Library::open(file, get_suite, impl_->options.abi));
}

const plugin::PluginDescription &Engine::load_linked(const plugin::StaticPlugin &linked) {
    return impl_->load_opened(plugin::Library::open_static(linked, get_suite, impl_->options.abi));
}

const plugin::PluginDescription &Engine::Impl::load_opened(std::unique_ptr<plugin::Library> lib) {
    for (const auto &dep : lib->description().depends)
        if (!find(dep))
            throw LoadError(LoadErrorKind::missing_dependency, "plugin '" + lib->description().id + "' (" +
                                                                   lib->path().string() + ") depends on '" + dep +
                                                                   "', which is not loaded; load it first");
    atoll_host &p = adopt(std::move(lib));
    initialise(p);
    return p.library->description();
}

void Engine::unload(const std::string &id) {
    if (auto *p = impl_->find(id)) impl_->unload(*p);
}

std::vector<const plugin::PluginDescription *> Engine::plugins() const {
    std::vector<const plugin::PluginDescription *> out;
    for (const auto &p : impl_->plugins) out.push_back(&p->library->description());
    return out;
}

bool Engine::is_loaded(const std::string &id) const { return impl_->find(id) != nullptr; }

namespace {

params::EntityKind &kind_of(Engine::Impl &im, const std::string &plugin, const std::string &kind) {
    return im.require(plugin).require_kind(kind);
}

// An edit of one kind's entities, then the plugin's generation moves on, so caches keyed on
// atoll.params' generation (shadow maps of its drawables) see entity edits too.
template <class F>
void edit_kind(Engine::Impl &im, const std::string &plugin, const std::string &kind, F &&f) {
    atoll_host &p = im.require(plugin);
    f(p.require_kind(kind));
    p.changed();
}

} // namespace

void Engine::apply_assignment(const std::string &assignment) {
    const auto a = params::parse_assignment(assignment);
    atoll_host &p = impl_->require(a.plugin);
    if (a.kind.empty()) {
        p.values.set_text(p.schema, p.schema.index_of(a.param), a.value);
    } else {
        p.require_kind(a.kind).set_text(a.entity, a.param, a.value);
    }
    p.changed();
}

void Engine::apply_entity_command(const std::string &reference, bool add) {
    const auto r = params::parse_entity_reference(reference);
    if (add) add_entity(r.plugin, r.kind, r.entity);
    else remove_entity(r.plugin, r.kind, r.entity);
}

void Engine::set_parameter(const std::string &plugin, const std::string &name, const atoll_value &value) {
    atoll_host &p = impl_->require(plugin);
    p.values.set_value(p.schema, p.schema.index_of(name), value);
    p.changed();
}

void Engine::set_string_parameter(const std::string &plugin, const std::string &name, const std::string &text) {
    atoll_host &p = impl_->require(plugin);
    p.values.set_string(p.schema, p.schema.index_of(name), text);
    p.changed();
}

std::string Engine::string_parameter(const std::string &plugin, const std::string &name) const {
    atoll_host &p = impl_->require(plugin);
    const size_t k = p.schema.index_of(name);
    if (p.schema.decls()[k].type != ATOLL_PARAM_STRING)
        throw ParamError(p.schema.decls()[k].full_name() + " is a " + params::type_name(p.schema.decls()[k].type) +
                         " parameter, not a string; read it with parameter");
    return p.values.texts[k];
}

atoll_value Engine::parameter(const std::string &plugin, const std::string &name) const {
    atoll_host &p = impl_->require(plugin);
    return p.values.values[p.schema.index_of(name)];
}

nlohmann::ordered_json Engine::parameter_json(const std::string &plugin, const std::string &name) const {
    atoll_host &p = impl_->require(plugin);
    return p.values.json(p.schema, p.schema.index_of(name));
}

void Engine::set_parameter_json(const std::string &plugin, const std::string &name,
                                const nlohmann::ordered_json &value) {
    atoll_host &p = impl_->require(plugin);
    p.values.set_json(p.schema, p.schema.index_of(name), value);
    p.changed();
}

std::vector<const params::ParamDecl *> Engine::parameters(const std::string &plugin) const {
    std::vector<const params::ParamDecl *> out;
    for (const auto &d : impl_->require(plugin).schema.decls()) out.push_back(&d);
    return out;
}

// ---------------------------------------------------------------------------------------------
// Entities

std::vector<const params::EntityKind *> Engine::entity_kinds(const std::string &plugin) const {
    std::vector<const params::EntityKind *> out;
    for (const auto &k : impl_->require(plugin).kinds) out.push_back(k.get());
    return out;
}

const params::EntityKind &Engine::entity_kind(const std::string &plugin, const std::string &kind) const {
    return kind_of(*impl_, plugin, kind);
}

void Engine::add_entity(const std::string &plugin, const std::string &kind, const std::string &name) {
    edit_kind(*impl_, plugin, kind, [&](params::EntityKind &k) { k.add(name); });
}

void Engine::duplicate_entity(const std::string &plugin, const std::string &kind, const std::string &name,
                              const std::string &copy) {
    edit_kind(*impl_, plugin, kind, [&](params::EntityKind &k) { k.duplicate(name, copy); });
}

void Engine::remove_entity(const std::string &plugin, const std::string &kind, const std::string &name) {
    edit_kind(*impl_, plugin, kind, [&](params::EntityKind &k) { k.remove(name); });
}

void Engine::rename_entity(const std::string &plugin, const std::string &kind, const std::string &name,
                           const std::string &new_name) {
    edit_kind(*impl_, plugin, kind, [&](params::EntityKind &k) { k.rename(name, new_name); });
}

void Engine::set_entity_parameter_json(const std::string &plugin, const std::string &kind, const std::string &entity,
                                       const std::string &param, const nlohmann::ordered_json &value) {
    edit_kind(*impl_, plugin, kind, [&](params::EntityKind &k) { k.set_json(entity, param, value); });
}

nlohmann::ordered_json Engine::entity_parameter_json(const std::string &plugin, const std::string &kind,
                                                     const std::string &entity, const std::string &param) const {
    const auto &k = kind_of(*impl_, plugin, kind);
    return k.find(entity).values.json(k.schema(), k.schema().index_of(param));
}

nlohmann::ordered_json Engine::entities_json(const std::string &plugin) const {
    nlohmann::ordered_json out = nlohmann::ordered_json::object();
    for (const auto &k : impl_->require(plugin).kinds) {
        auto &list = out[k->name()] = nlohmann::ordered_json::array();
        for (const auto &e : k->entities()) {
            nlohmann::ordered_json item = {{"name", e.name}};
            for (size_t i = 0; i < k->schema().size(); ++i)
                item[k->schema().decls()[i].name] = e.values.json(k->schema(), i);
            list.push_back(std::move(item));
        }
    }
    return out;
}

void Engine::set_entity_loaded_name(const std::string &plugin, const std::string &kind, const std::string &entity,
                                    const std::string &loaded_name) {
    // What the plugin reads does not change, so neither do the generations.
    kind_of(*impl_, plugin, kind).find(entity).loaded_name = loaded_name;
}

void Engine::set_enabled(const std::string &plugin, bool on) {
    atoll_host &p = impl_->require(plugin);
    if (p.enabled != on) impl_->dirty = true;
    p.enabled = on;
}

bool Engine::enabled(const std::string &plugin) const { return impl_->require(plugin).enabled; }
// For the viewer

std::vector<std::string> Engine::panel_titles(const std::string &plugin) const {
    std::vector<std::string> out;
    for (const auto &p : impl_->require(plugin).panels) out.push_back(p.title);
    return out;
}

void Engine::draw_panel(const std::string &plugin, size_t index, const atoll_widgets &widgets) {
    atoll_host &p = impl_->require(plugin);
    if (index >= p.panels.size())
        throw ParamError("plugin '" + p.short_name + "' has no panel " + std::to_string(index) + " (it registered " +
                         std::to_string(p.panels.size()) + ")");
    const auto &panel = p.panels[index];
    LedgerScope scope(&p.ledger);
    panel.desc.draw(panel.desc.user, &widgets);
}

uint32_t Engine::output_texture() const { return impl_->texture_of(impl_->resolved_output); }
const std::string &Engine::output_resource() const { return impl_->resolved_output; }

std::filesystem::path Engine::library_path(const std::string &plugin) const {
    return impl_->require(plugin).library->path();
}

size_t Engine::gl_object_count(const std::string &plugin) const { return impl_->require(plugin).ledger.size(); }

std::vector<std::filesystem::path> Engine::shader_files(const std::string &plugin) const {
    std::vector<std::filesystem::path> out;
    for (const auto &build : impl_->require(plugin).shader_builds)
        for (const auto &stage : build)
            if (std::find(out.begin(), out.end(), stage.file) == out.end()) out.push_back(stage.file);
    return out;
}

std::vector<std::filesystem::path> Engine::shader_dirs() const { return impl_->shader_dirs(); }

std::string Engine::check_shaders(const std::string &plugin) const {
    std::string errors;
    for (const auto &build : impl_->require(plugin).shader_builds) {
        std::string log_text;
        if (const GLuint p = gl::build_program(build, impl_->shader_dirs(), log_text)) glDeleteProgram(p);
        else errors += log_text.empty() ? std::string("a program failed to link\n") : log_text;
    }
    return errors;
}

} // namespace atl::host

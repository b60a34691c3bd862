// The test host behind atoll/testhost.hpp and `atoll-test-host`: the real host (atoll_core)
// with nothing loaded but the plugin under test, so an isolation test exercises the code path
// users run, not a mock of it.
#include "atoll/testhost.hpp"

#include "canvas.hpp"
#include "gl/gl_context.hpp"
#include "host/host.hpp"
#include "image/image.hpp"
#include "metrics/harness.hpp"
#include "metrics/stress_run.hpp"
#include "metrics/image_metrics.hpp"
#include "metrics/table.hpp"
#include "params/parameter.hpp"
#include "util/log.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <tuple>

#ifndef ATOLL_TESTHOST_SHADER_RELATIVE_DIR
#error "the build defines ATOLL_TESTHOST_SHADER_RELATIVE_DIR (shared shaders relative to this library)"
#endif

namespace atl::testhost {
namespace fs = std::filesystem;

namespace {

// One context per process, never destroyed: tests create many hosts in a row, and tearing an
// EGL context down during static destruction races Mesa's own exit handlers.
gl::Context &context() {
    static gl::Context *ctx = [] {
        auto c = gl::create_headless_context();
        gl::enable_debug_output();
        return c.release();
    }();
    return *ctx;
}

// The shared GLSL library installed beside this library (<prefix>/lib -> <prefix>/share/...);
// the build tree mirrors that layout, so the same relative path works there.
fs::path default_shader_dir() {
    Dl_info info{};
    if (!dladdr(reinterpret_cast<void *>(&default_shader_dir), &info) || !info.dli_fname)
        throw std::runtime_error("atoll test host: cannot locate its own library (dladdr failed); "
                                 "pass Options::shader_dirs");
    return (fs::absolute(info.dli_fname).parent_path() / ATOLL_TESTHOST_SHADER_RELATIVE_DIR).lexically_normal();
}

// The widget table has no user pointer (ImGui's is global too): the panel being drawn is
// found through this, set only for the duration of one draw_panel call.
struct PanelRecorder {
    std::vector<std::string> lines;
    const std::map<std::string, std::vector<float>> *input = nullptr;
    const std::vector<float> *edit(const char *label) const {
        auto it = input->find(label ? label : "");
        return it == input->end() || it->second.empty() ? nullptr : &it->second;
    }
};
thread_local PanelRecorder *t_recorder = nullptr;

std::string num(float v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

const atoll_widgets k_recording_widgets = {
    sizeof(atoll_widgets),
    [](const char *label, float *value, float, float) -> int {
        const auto *e = t_recorder->edit(label);
        if (e) *value = (*e)[0];
        t_recorder->lines.push_back(std::string("slider_float ") + label + " " + num(*value));
        return e != nullptr;
    },
    [](const char *label, int *value) -> int {
        const auto *e = t_recorder->edit(label);
        if (e) *value = (*e)[0] != 0.0f;
        t_recorder->lines.push_back(std::string("checkbox ") + label + " " + std::to_string(*value));
        return e != nullptr;
    },
    [](const char *label, float rgb[3]) -> int {
        const auto *e = t_recorder->edit(label);
        if (e)
            for (size_t k = 0; k < 3; ++k) rgb[k] = (*e)[std::min(k, e->size() - 1)];
        t_recorder->lines.push_back(std::string("color_edit3 ") + label + " " + num(rgb[0]) + "," + num(rgb[1]) + "," +
                                    num(rgb[2]));
        return e != nullptr;
    },
    [](const char *label, int *current, const char *const *items, int count) -> int {
        const auto *e = t_recorder->edit(label);
        if (e) *current = static_cast<int>((*e)[0]);
        const bool valid = *current >= 0 && *current < count && items;
        t_recorder->lines.push_back(std::string("combo ") + label + " " +
                                    (valid ? items[*current] : "<index " + std::to_string(*current) + ">"));
        return e != nullptr;
    },
    [](const char *text) { t_recorder->lines.push_back(std::string("text ") + (text ? text : "")); },
};

// "name" and "kind[entity]..." are the plugin's own; anything with a dot before its first
// bracket names its plugin ("org.atoll.sky.turbidity", "org.atoll.lighting.spot_light[a]").
std::string qualified(const std::string &id, const std::string &key) {
    const auto end = std::min(key.find('['), key.find('='));
    return key.find('.') < end ? key : id + "." + key;
}

// Read by some pass, and created (written without being read) by none.
bool wants_canvas(const std::vector<graph::PassInfo> &passes, const std::string &resource) {
    bool read = false;
    for (const auto &p : passes) {
        const bool reads = std::count(p.reads.begin(), p.reads.end(), resource) > 0;
        if (!reads && std::count(p.writes.begin(), p.writes.end(), resource)) return false;
        read = read || reads;
    }
    return read;
}

image::Image to_core(const Image &in) { return {in.width, in.height, in.pixels}; }
Image from_core(image::Image in) { return {in.width, in.height, std::move(in.pixels)}; }

// Anything the core throws leaves as std::runtime_error with the same message, so callers
// need no core header (and no core type's RTTI crosses this library's boundary).
template <class F>
auto rethrow(F &&f) -> decltype(f()) {
    try {
        return f();
    } catch (const std::runtime_error &) {
        throw;
    } catch (const std::exception &e) {
        throw std::runtime_error(e.what());
    }
}

} // namespace

struct TestHost::Impl {
    Options options;
    std::vector<std::string> lines;
    log::Sink previous;
    std::unique_ptr<host::Engine> host;
    std::string id, resource_dir;
    std::vector<std::string> live;
    double time = 0;
    uint64_t frame = 0;
};

Finiteness finiteness(const Image &image) {
    const auto n = metrics::count_non_finite(to_core(image));
    return {n.nan_pixels, n.inf_pixels, n.max_abs};
}

void write_image(const std::string &path, const Image &image) {
    rethrow([&] { image::write_image(path, to_core(image)); });
}

TestHost::TestHost(const std::string &plugin_file, Options options) : impl_(std::make_unique<Impl>()) {
    auto &m = *impl_;
    m.options = std::move(options);
    m.previous = log::set_sink([&m](log::Level level, const std::string &line) {
        m.lines.push_back(std::string(log::level_name(level)) + ": " + line);
        if (m.options.echo_log && m.previous) m.previous(level, line);
    });
    try {
        context();
        host::HostOptions o;
        o.search.use_environment = false; // alone: nothing but the files named here
        o.search.use_install_dir = false;
        o.strict_resource_names = true; // a plugin under test must not misspell what it reads
        if (m.options.shader_dirs.empty()) o.shader_dirs = {default_shader_dir()};
        for (const auto &d : m.options.shader_dirs) o.shader_dirs.emplace_back(d);
        m.host = std::make_unique<host::Engine>(o);
        m.host->settings().width = m.options.width;
        m.host->settings().height = m.options.height;
        m.host->settings().output = m.options.output;
        for (const auto &helper : m.options.helpers) m.host->load_file(helper);
        m.id = m.host->load_file(plugin_file).id;
        m.resource_dir = (fs::absolute(plugin_file).parent_path() / m.id).lexically_normal().string();
        const auto passes = m.host->registered_passes();
        const bool color = wants_canvas(passes, "scene.color"), depth = wants_canvas(passes, "scene.depth");
        if (m.options.canvas && (color || depth)) {
            m.host->load_linked(canvas_plugin());
            m.host->apply_assignment(std::string(k_canvas_id) + ".color=" + (color ? "true" : "false"));
            m.host->apply_assignment(std::string(k_canvas_id) + ".depth=" + (depth ? "true" : "false"));
        }
    } catch (const std::exception &e) {
        m.host.reset();
        log::set_sink(m.previous);
        throw std::runtime_error(e.what());
    }
}

TestHost::~TestHost() {
    impl_->host.reset(); // unloads the plugins while the context is current
    log::set_sink(impl_->previous);
}

const std::string &TestHost::id() const { return impl_->id; }
std::string TestHost::resource_dir() const { return impl_->resource_dir; }

std::vector<std::string> TestHost::parameters() const {
    std::vector<std::string> out;
    for (const auto *d : impl_->host->parameters(impl_->id)) out.push_back(d->name);
    return out;
}

std::vector<std::string> TestHost::passes() const {
    std::vector<std::string> out;
    for (const auto &p : impl_->host->pass_infos()) out.push_back(p.name);
    return out;
}

std::vector<std::string> TestHost::live_passes() const { return impl_->live; }

void TestHost::set(const std::string &assignment) {
    rethrow([&] { impl_->host->apply_assignment(qualified(impl_->id, assignment)); });
}

void TestHost::add(const std::string &entity) {
    rethrow([&] { impl_->host->apply_entity_command(qualified(impl_->id, entity), true); });
}

void TestHost::remove(const std::string &entity) {
    rethrow([&] { impl_->host->apply_entity_command(qualified(impl_->id, entity), false); });
}

std::string TestHost::get(const std::string &name) const {
    return rethrow([&] {
        for (const auto *d : impl_->host->parameters(impl_->id))
            if (d->name == name)
                return d->type == ATOLL_PARAM_STRING ? impl_->host->string_parameter(impl_->id, name)
                                                     : params::to_string(*d, impl_->host->parameter(impl_->id, name));
        impl_->host->parameter(impl_->id, name); // throws the host's message listing what exists
        return std::string();
    });
}

void TestHost::set_size(uint32_t width, uint32_t height) {
    impl_->host->settings().width = width;
    impl_->host->settings().height = height;
}
void TestHost::set_output(const std::string &resource) { impl_->host->settings().output = resource; }
void TestHost::set_enabled(bool enabled) { impl_->host->set_enabled(impl_->id, enabled); }

double TestHost::render(uint32_t frames, double dt) {
    return rethrow([&] {
        double ms = 0;
        for (uint32_t k = 0; k < frames; ++k) {
            const auto stats = impl_->host->render_frame(impl_->time, impl_->frame++);
            impl_->time += dt;
            ms = stats.cpu_ms;
            impl_->live.clear();
            for (const auto &p : stats.passes) impl_->live.push_back(p.name);
        }
        return ms;
    });
}

Image TestHost::read(const std::string &resource) const {
    return rethrow([&] { return from_core(impl_->host->read_resource(resource)); });
}

std::vector<std::string> TestHost::panels() const { return impl_->host->panel_titles(impl_->id); }

std::vector<std::string> TestHost::draw_panel(size_t index, const std::map<std::string, std::vector<float>> &input) {
    PanelRecorder recorder;
    recorder.input = &input;
    t_recorder = &recorder;
    try {
        impl_->host->draw_panel(impl_->id, index, k_recording_widgets);
    } catch (const std::exception &e) {
        t_recorder = nullptr;
        throw std::runtime_error(e.what());
    }
    t_recorder = nullptr;
    return recorder.lines;
}

const std::vector<std::string> &TestHost::log() const { return impl_->lines; }
bool TestHost::log_contains(const std::string &text) const {
    for (const auto &l : impl_->lines)
        if (l.find(text) != std::string::npos) return true;
    return false;
}

std::vector<StressResult> TestHost::run_stress(const std::string &file, const std::string &only) {
    auto &h = *impl_->host;
    const std::string path = file.empty() ? impl_->resource_dir + "/stress.json" : file;
    std::ifstream in(path);
    if (!in)
        throw std::runtime_error(path + ": no stress catalogue for plugin '" + impl_->id +
                                 "'; ship one as STRESS_CASES in atoll_add_plugin or name the file");
    std::stringstream text;
    text << in.rdbuf();
    const auto base = h.settings();
    const auto cases = rethrow([&] { return metrics::parse_stress_file(text.str(), path, impl_->id, base.camera); });

    // Every case starts from the same state: the plugins and settings as they are now.
    const metrics::HostSnapshot start(h);
    std::vector<StressResult> results;
    for (const auto &c : cases) {
        if (!only.empty() && only != c.name) continue;
        start.restore(h);
        const auto r = metrics::run_stress_case(h, c, impl_->time, impl_->frame++);
        results.push_back({plugin::short_name(c.plugin) + "." + c.name, r.pass, r.detail});
    }
    start.restore(h);
    if (results.empty() && !only.empty()) throw std::runtime_error(path + ": no stress case '" + only + "'");
    return results;
}

} // namespace atl::testhost

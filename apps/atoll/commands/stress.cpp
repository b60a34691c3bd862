// stress: each plugin's catalogue of extreme settings, rendered into the float output and
// checked for NaN, Inf and values beyond the catalogue's bound.
#include "commands/commands.hpp"

#include "metrics/harness.hpp"
#include "metrics/image_metrics.hpp"
#include "metrics/table.hpp"
#include "params/parameter.hpp"
#include "plugin/plugin_library.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

namespace atl::cli {
namespace {

namespace fs = std::filesystem;

// stress.json sits in the plugin's resource folder, <plugin dir>/<id>/, found as the host
// found the plugin: linked in (its files are installed beside the host) or by the search.
std::vector<metrics::StressCase> load_cases(const Options &o, const host::Host &host, const scene::Scene &scene,
                                            std::vector<std::string> &looked_at) {
    const auto dirs = plugin::search_dirs(host_options(o).search);
    std::vector<metrics::StressCase> out;
    for (const auto *p : host.plugins()) {
        const fs::path folder = plugin::find_static(p->id) ? plugin::install_plugin_dir()
                                                           : plugin::find_library(p->id, dirs).parent_path();
        const fs::path file = folder / p->id / "stress.json";
        looked_at.push_back(file.string());
        if (!fs::exists(file)) continue;
        std::ifstream in(file);
        std::stringstream text;
        text << in.rdbuf();
        auto cases = metrics::parse_stress_file(text.str(), file.string(), p->id, scene.camera);
        out.insert(out.end(), cases.begin(), cases.end());
    }
    return out;
}

std::string display_name(const metrics::StressCase &c) { return plugin::short_name(c.plugin) + "." + c.name; }

// Keys name the case's own plugin's parameters, or another's as "plugin.param".
void apply(host::Host &host, const metrics::StressCase &c) {
    for (const auto &[key, value] : c.set.items()) {
        const auto dot = key.rfind('.');
        const std::string plugin = dot == std::string::npos ? c.plugin : key.substr(0, dot);
        const std::string name = dot == std::string::npos ? key : key.substr(dot + 1);
        host.set_parameter_json(plugin, name, value); // throws the host's message listing the parameters
    }
}

struct Outcome {
    bool pass = false;
    std::string detail;
};

Outcome run_case(host::Host &host, const metrics::StressCase &c, double time) {
    metrics::NonFinite bad;
    try {
        apply(host, c);
        host.render_frame(time, 0);
        bad = metrics::count_non_finite(host.read_resource(host.output_resource()));
    } catch (const std::exception &e) {
        const std::string what = e.what();
        if (!c.expect_reject) return {false, "refused: " + what};
        if (what.find(c.message) == std::string::npos)
            return {false, "refused, but the message lacks \"" + c.message + "\": " + what};
        return {true, "refused as expected: " + what};
    }
    if (c.expect_reject) return {false, "accepted, but the case expects a refusal containing \"" + c.message + "\""};
    const std::string counts = "nan " + std::to_string(bad.nan_pixels) + "  inf " + std::to_string(bad.inf_pixels) +
                               "  max|v| " + metrics::format_number(bad.max_abs) + "  bound " +
                               metrics::format_number(c.bound);
    std::string why;
    if (bad.nan_pixels) why += std::to_string(bad.nan_pixels) + " pixels hold NaN; ";
    if (bad.inf_pixels) why += std::to_string(bad.inf_pixels) + " pixels hold Inf; ";
    if (bad.max_abs > c.bound) why += "a value exceeds the bound; ";
    if (why.empty()) return {true, counts};
    return {false, counts + ": " + why.substr(0, why.size() - 2)};
}

} // namespace

int cmd_stress(const Options &o) {
    auto s = open_session(o, PassClock::none);
    auto &host = *s.host;
    std::vector<std::string> looked_at;
    const auto cases = load_cases(o, host, s.scene, looked_at);
    if (cases.empty()) {
        std::string files;
        for (const auto &f : looked_at) files += "\n  " + f;
        throw std::runtime_error(s.scene.path + ": no plugin of this scene ships stress cases; looked for:" + files);
    }
    std::vector<const metrics::StressCase *> chosen;
    for (const auto &c : cases)
        if (o.stress_case == "all" || o.stress_case == c.name || o.stress_case == display_name(c) ||
            o.stress_case == c.full_name())
            chosen.push_back(&c);
    if (chosen.empty()) {
        std::string names;
        for (const auto &c : cases) names += (names.empty() ? "" : ", ") + display_name(c);
        throw std::runtime_error("no stress case '" + o.stress_case + "' in this scene's plugins; the cases: " + names +
                                 " (or all)");
    }

    // Every case starts from the scene as loaded: parameters, size and camera are put back.
    // As JSON, which holds every type (strings too) and reads back exactly.
    struct Saved {
        std::string plugin, name;
        nlohmann::ordered_json value;
    };
    std::vector<Saved> saved;
    for (const auto *p : host.plugins())
        for (const auto *d : host.parameters(p->id)) saved.push_back({p->id, d->name, host.parameter_json(p->id, d->name)});
    const host::RenderSettings base = host.settings();
    const double time = o.time.value_or(s.scene.time);

    size_t failed = 0;
    for (const auto *c : chosen) {
        for (const auto &v : saved) host.set_parameter_json(v.plugin, v.name, v.value);
        host.settings() = base;
        if (c->size) {
            host.settings().width = c->size->first;
            host.settings().height = c->size->second;
        }
        if (c->camera) host.settings().camera = *c->camera;
        const Outcome r = run_case(host, *c, time);
        failed += !r.pass;
        std::printf("%s  %-36s %s\n", r.pass ? "PASS" : "FAIL", display_name(*c).c_str(), r.detail.c_str());
        std::fflush(stdout);
    }
    std::printf("%zu cases: %zu passed, %zu failed\n", chosen.size(), chosen.size() - failed, failed);
    return failed ? 1 : 0;
}

} // namespace atl::cli

// stress: each plugin's catalogue of extreme settings, rendered into the float output and
// checked for NaN, Inf and values beyond the catalogue's bound.
#include "commands/commands.hpp"

#include "metrics/harness.hpp"
#include "metrics/stress_run.hpp"
#include "plugin/plugin_library.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

namespace atl::cli {
namespace {

namespace fs = std::filesystem;

// stress.json sits in the plugin's resource folder, <plugin dir>/<id>/, found as the host
// found the plugin: linked in (its files are installed beside the host) or by the search.
std::vector<metrics::StressCase> load_cases(const Options &o, const host::Engine &host, const scene::Scene &scene,
                                            std::vector<std::string> &looked_at) {
    const auto dirs = plugin::search_dirs(host_options(o).search);
    std::vector<metrics::StressCase> out;
    for (const auto *p : host.plugins()) {
        const fs::path folder =
            plugin::find_static(p->id) ? plugin::install_plugin_dir() : plugin::find_library(p->id, dirs).parent_path();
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

} // namespace

int cmd_stress(const Options &o) {
    auto s = load_scene(o, PassClock::none);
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

    // Every case starts from the scene as loaded, with the command line's changes.
    const metrics::HostSnapshot start(host);
    const double time = o.time.value_or(s.scene.time);

    size_t failed = 0;
    std::string table_of;
    for (const auto *c : chosen) {
        start.restore(host);
        if (c->plugin != table_of) { // one table per plugin
            std::printf("%s== %s\n", table_of.empty() ? "" : "\n", plugin::short_name(c->plugin).c_str());
            table_of = c->plugin;
        }
        const auto r = metrics::run_stress_case(host, *c, time);
        failed += !r.pass;
        std::printf("%s  %-36s %s\n", r.pass ? "PASS" : "FAIL", display_name(*c).c_str(), r.detail.c_str());
        std::fflush(stdout);
    }
    start.restore(host);
    std::printf("%zu cases: %zu passed, %zu failed\n", chosen.size(), chosen.size() - failed, failed);
    return failed ? 1 : 0;
}

} // namespace atl::cli

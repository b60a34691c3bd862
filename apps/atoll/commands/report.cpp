// report: one self-contained HTML page per scene: the image, the frame graph (atoll graph), and
// for each plugin the error-against-time plot of each quality knob with its Pareto set and the
// images at the reference and at each Pareto setting (atoll sweep), its stress table (atoll
// stress) and its passes' times (atoll bench --sync). Each part runs as a child `atoll`
// process, so a crash or a GL error in one part is reported on the page instead of losing the
// others.
#include "commands/commands.hpp"

#include "metrics/table.hpp"
#include "params/parameter.hpp"
#include "plugin/plugin_library.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <unistd.h>

namespace atl::cli {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path &path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string html_escape(const std::string &s) {
    std::string out;
    for (char c : s) {
        switch (c) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        default: out += c;
        }
    }
    return out;
}

// This program again, with the scene options the report was given.
struct Child {
    std::string self, common;
    // Runs `atoll ARGS`, stdout into `out` and stderr into `err` (both into `out` when empty);
    // returns the exit status.
    int run(const std::string &args, const fs::path &out, const fs::path &err = {}) const {
        const std::string cmd = shell_quote(self) + " " + args + common + " > " + shell_quote(out.string()) +
                                (err.empty() ? " 2>&1" : " 2> " + shell_quote(err.string()));
        const int status = std::system(cmd.c_str());
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
    }
};

struct Knob {
    std::string plugin, name; // plugin short name, parameter
    std::string values;       // for --knob: ref:R,v1,...
};

std::string knob_values(const params::ParamDecl &d) {
    std::string v = "ref:" + params::to_string(d, d.reference_value);
    // A plugin may list its reference among the settings too; the sweep takes each value once.
    const double reference = d.type == ATOLL_PARAM_FLOAT ? d.reference_value.f : double(d.reference_value.i);
    for (double s : d.sweep_values)
        if (s != reference) v += "," + metrics::format_number(s);
    return v;
}

std::string failed_part(const std::string &what, int status, const fs::path &log) {
    return "<p class=\"fail\">" + html_escape(what) + " failed (exit status " + std::to_string(status) +
           "); its output: <a href=\"" + html_escape(log.filename().string()) + "\">" +
           html_escape(log.filename().string()) + "</a></p>\n";
}

// In motion (--time-step): the temporal plot, and the frames of the setting with the largest
// jump around that jump, above the reference's frames of the same numbers.
std::string temporal_part(const metrics::Table &t, const fs::path &dir, const std::string &rel) {
    std::string h;
    if (fs::exists(dir / rel / "temporal.png"))
        h += "<img class=\"plot\" src=\"" + html_escape(rel + "/temporal.png") + "\" alt=\"temporal error\">\n";
    size_t worst = 0;
    double jump = 0;
    for (size_t r = 0; r < t.rows.size(); ++r)
        if (const double j = std::strtod(t.at(r, "max_jump").c_str(), nullptr); t.at(r, "reference") != "1" && j > jump)
            jump = j, worst = r;
    if (jump == 0) return h + "<p>No setting adds a frame-to-frame change to the reference's.</p>\n";
    const long frame = std::strtol(t.at(worst, "max_jump_frame").c_str(), nullptr, 10);
    std::string strip[2];
    for (long f = frame - 1; f <= frame + 1; ++f) {
        const std::string name = "-frame-" + std::to_string(f) + ".png";
        const std::string mine = rel + "/images/setting-" + t.at(worst, "setting") + name,
                          ref = rel + "/images/setting-0" + name;
        if (!fs::exists(dir / mine) || !fs::exists(dir / ref)) continue;
        strip[0] += "<figure><img src=\"" + html_escape(mine) + "\" alt=\"frame " + std::to_string(f) +
                    "\"><figcaption>frame " + std::to_string(f) + "</figcaption></figure>\n";
        strip[1] += "<figure><img src=\"" + html_escape(ref) + "\" alt=\"reference frame " + std::to_string(f) +
                    "\"><figcaption>reference, frame " + std::to_string(f) + "</figcaption></figure>\n";
    }
    return h + "<p>The largest one-frame jump: <code>" + html_escape(t.at(worst, "label")) + "</code>, " +
           t.at(worst, "max_jump") + " into frame " + std::to_string(frame) + "; the frames around it:</p>\n" +
           "<div class=\"images\">\n" + strip[0] + "</div>\n<div class=\"images\">\n" + strip[1] + "</div>\n";
}

// The sweep of one knob: plot, table, and the images of the reference and the Pareto set.
std::string sweep_section(const Child &child, const fs::path &dir, const std::string &scene, const Knob &k,
                          uint32_t frames, const std::string &motion) {
    const std::string id = k.plugin + "." + k.name;
    const fs::path sub = dir / ("sweep-" + id);
    const fs::path log = dir / ("sweep-" + id + ".log");
    const int status =
        child.run("sweep " + shell_quote(scene) + " --images --frames " + std::to_string(frames) + motion + " -o " +
                      shell_quote(sub.string()) + " --knob " + shell_quote(id + "=" + k.values),
                  log);
    std::string h = "<h3>Quality knob <code>" + html_escape(id) + "</code></h3>\n";
    if (status != 0) return h + failed_part("atoll sweep", status, log);
    const auto t = metrics::parse_csv(read_text(sub / "sweep.csv"));
    const std::string rel = sub.filename().string();
    if (fs::exists(sub / "sweep.png"))
        h += "<img class=\"plot\" src=\"" + html_escape(rel + "/sweep.png") + "\" alt=\"error against time of " +
             html_escape(id) + "\">\n";
    const bool moving = std::find(t.header.begin(), t.header.end(), "temporal_mean") != t.header.end();
    const bool rounds = std::find(t.header.begin(), t.header.end(), "rounds") != t.header.end();
    const std::string ratio = t.rows.empty() ? "" : t.at(0, "pareto_by");
    h += std::string("<table><tr><th>setting</th><th>frame ms (median)</th>") +
         (rounds ? "<th>time over the reference's (95% interval, rounds)</th>" : "") +
         "<th>RMSE</th><th>PSNR dB</th><th>SSIM</th>"
         "<th>FLIP</th>" +
         (moving ? "<th>temporal mean</th><th>temporal p99</th><th>largest jump</th><th>flickering</th>" : "") +
         "<th>Pareto</th></tr>\n";
    std::string images;
    for (size_t r = 0; r < t.rows.size(); ++r) {
        const bool pareto = t.at(r, "pareto") == "1", reference = t.at(r, "reference") == "1";
        h += std::string("<tr") + (pareto ? " class=\"pareto\"" : "") + "><td>" + html_escape(t.at(r, "label")) +
             "</td><td>" + t.at(r, "frame_ms_median") + "</td><td>" +
             (rounds ? t.at(r, ratio) + " (" + t.at(r, ratio + "_low") + ".." + t.at(r, ratio + "_high") + ", " +
                           t.at(r, "rounds") + ")</td><td>"
                     : "") +
             t.at(r, "rmse") + "</td><td>" + t.at(r, "psnr_db") + "</td><td>" + t.at(r, "ssim") + "</td><td>" +
             t.at(r, "flip") + "</td><td>" +
             (moving ? t.at(r, "temporal_mean") + "</td><td>" + t.at(r, "temporal_p99") + "</td><td>" +
                           t.at(r, "max_jump") + "</td><td>" + t.at(r, "flicker_share") + "</td><td>"
                     : "") +
             (pareto ? "yes" : "") + "</td></tr>\n";
        const std::string image = rel + "/images/setting-" + t.at(r, "setting") + ".png";
        if ((pareto || reference) && fs::exists(dir / image))
            images += "<figure><img src=\"" + html_escape(image) + "\" alt=\"" + html_escape(t.at(r, "label")) +
                      "\"><figcaption>" + html_escape(t.at(r, "label")) + "</figcaption></figure>\n";
    }
    h += "</table>\n<div class=\"images\">\n" + images + "</div>\n";
    return moving ? h + temporal_part(t, dir, rel) : h;
}

} // namespace

int cmd_report(const Options &o) {
    const fs::path dir = o.output;
    fs::create_directories(dir);
    const uint32_t frames = o.frames.value_or(3);
    Child child{fs::read_symlink("/proc/self/exe").string(), ""};
    for (const auto &s : o.sets) child.common += " --set " + shell_quote(s);
    for (const auto &a : o.adds) child.common += " --add " + shell_quote(a);
    for (const auto &r : o.removes) child.common += " --remove " + shell_quote(r);
    for (const auto &d : o.disables) child.common += " --disable " + shell_quote(d);
    if (!o.preset.empty()) child.common += " --preset " + shell_quote(o.preset);
    for (const auto &d : o.plugin_dirs) child.common += " --plugin-dir " + shell_quote(d.string());
    if (o.size) child.common += " --size " + std::to_string(o.size->first) + "x" + std::to_string(o.size->second);
    if (o.time) child.common += " --time " + metrics::format_number(*o.time);
    const std::string scene = fs::absolute(o.scene).string();
    // The sweeps in motion, with at least the three frames flicker needs.
    const std::string motion = o.time_step ? " --time-step " + metrics::format_number(*o.time_step) : "";
    const uint32_t sweep_frames = o.time_step ? std::max<uint32_t>(frames, 3) : frames;

    // Which plugins and knobs: from a host on the scene, released before the children run.
    std::vector<std::string> plugins;
    std::vector<Knob> knobs;
    std::string renderer;
    {
        auto s = load_scene(o, PassClock::none);
        renderer = s.context->renderer();
        for (const auto *p : s.host->plugins()) {
            plugins.push_back(plugin::short_name(p->id));
            for (const auto *d : s.host->parameters(p->id))
                if ((d->flags & ATOLL_PARAM_QUALITY_KNOB) && !d->sweep_values.empty())
                    knobs.push_back({plugin::short_name(p->id), d->name, knob_values(*d)});
        }
    }

    // The whole scene once: rendered image, bench (per-pass times) and stress.
    std::string head;
    const int render_status = child.run(
        "render " + shell_quote(scene) + " -o " + shell_quote((dir / "scene.png").string()), dir / "render.log");
    const int bench_status =
        child.run("bench " + shell_quote(scene) + " --sync --json --frames " + std::to_string(frames),
                  dir / "bench.json", dir / "bench.log");
    const int stress_status = child.run("stress " + shell_quote(scene) + " --case all", dir / "stress.txt");
    const int graph_status = child.run(
        "graph " + shell_quote(scene) + " -o " + shell_quote((dir / "graph.svg").string()), dir / "graph.log");
    nlohmann::json bench;
    if (bench_status == 0) bench = nlohmann::json::parse(read_text(dir / "bench.json"), nullptr, false);
    // stress.txt: "== plugin" headers, then "PASS|FAIL  plugin.case  detail" lines.
    std::map<std::string, std::vector<std::array<std::string, 3>>> stress;
    {
        std::istringstream lines(read_text(dir / "stress.txt"));
        for (std::string line; std::getline(lines, line);) {
            if (!line.starts_with("PASS  ") && !line.starts_with("FAIL  ")) continue;
            std::istringstream f(line.substr(6));
            std::string name, detail;
            f >> name;
            std::getline(f >> std::ws, detail);
            stress[name.substr(0, name.find('.'))].push_back({line.substr(0, 4), name, detail});
        }
    }

    std::string body;
    if (render_status == 0) body += "<img class=\"scene\" src=\"scene.png\" alt=\"the scene as written\">\n";
    else body += failed_part("atoll render", render_status, dir / "render.log");
    if (bench_status == 0 && bench.is_object() && bench.contains("frame_ms"))
        body += "<p>Frame: " + metrics::format_number(bench["frame_ms"]["median"].get<double>()) + " ms median over " +
                std::to_string(frames) +
                " frames (wall clock, GPU drained, each pass timed with glFinish around it), " + html_escape(renderer) +
                ".</p>\n";
    else body += failed_part("atoll bench", bench_status, dir / "bench.log");
    if (stress_status > 1) body += failed_part("atoll stress", stress_status, dir / "stress.txt");
    if (graph_status == 0)
        body += "<h2>Frame graph</h2>\n<img class=\"graph\" src=\"graph.svg\" alt=\"the compiled frame graph: passes "
                "by plugin in execution order, resources, culled passes grey\">\n";
    else body += failed_part("atoll graph", graph_status, dir / "graph.log");

    for (const auto &plugin : plugins) {
        body += "<section>\n<h2>" + html_escape(plugin) + "</h2>\n";
        if (bench.is_object() && bench.contains("passes")) {
            std::string rows;
            for (const auto &p : bench["passes"])
                if (plugin::short_name(p.value("plugin", "")) == plugin)
                    rows += "<tr><td>" + html_escape(p.value("name", "")) + "</td><td>" +
                            metrics::format_number(p["wall_ms"]["median"].get<double>()) + "</td></tr>\n";
            if (!rows.empty())
                body +=
                    "<h3>Passes</h3>\n<table><tr><th>pass</th><th>wall ms (median)</th></tr>\n" + rows + "</table>\n";
        }
        for (const auto &k : knobs)
            if (k.plugin == plugin) body += sweep_section(child, dir, scene, k, sweep_frames, motion);
        if (auto it = stress.find(plugin); it != stress.end()) {
            size_t passed = 0;
            std::string rows;
            for (const auto &[verdict, name, detail] : it->second) {
                passed += verdict == "PASS";
                rows += "<tr class=\"" + std::string(verdict == "PASS" ? "pass" : "fail") + "\"><td>" + verdict +
                        "</td><td>" + html_escape(name) + "</td><td>" + html_escape(detail) + "</td></tr>\n";
            }
            body += "<h3>Stress cases: " + std::to_string(passed) + " of " + std::to_string(it->second.size()) +
                    " pass</h3>\n<table><tr><th></th><th>case</th><th>result</th></tr>\n" + rows + "</table>\n";
        }
        body += "</section>\n";
    }

    const std::string title = "Atoll report: " + fs::path(o.scene).filename().string();
    const std::string page =
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + html_escape(title) +
        "</title>\n<style>\nbody{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}\n"
        "table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #ccc;padding:2px 8px;font-size:90%}\n"
        "tr.pareto td{background:#fde8e4}tr.fail td,p.fail{color:#b00020}img.plot{max-width:100%}\n"
        "img.scene,img.graph{max-width:100%}.images{display:flex;flex-wrap:wrap;gap:8px}\n"
        "figure{margin:0}figure img{width:260px}figcaption{font-size:80%}\n</style>\n</head>\n<body>\n<h1>" +
        html_escape(title) + "</h1>\n" + body + "</body>\n</html>\n";
    std::ofstream(dir / "index.html") << page;
    std::printf("wrote %s\n", (dir / "index.html").string().c_str());
    return 0;
}

} // namespace atl::cli

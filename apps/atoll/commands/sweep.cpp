// sweep: error against time for every setting of the scene's quality knobs.
#include "commands/commands.hpp"

#include "image/image.hpp"
#include "metrics/harness.hpp"
#include "metrics/stress_run.hpp"
#include "metrics/image_metrics.hpp"
#include "metrics/table.hpp"
#include "metrics/temporal.hpp"
#include "metrics/timing.hpp"
#include "params/parameter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <tuple>
#include <unistd.h>

namespace atl::cli {
namespace {

namespace fs = std::filesystem;
using params::ParamDecl;

// One swept parameter: the values it takes and the one the reference uses.
struct Axis {
    std::string plugin; // id, for the host
    const ParamDecl *decl;
    std::vector<atoll_value> values;
    atoll_value reference;
    std::string name() const { return decl->full_name(); }
};

bool is_scalar(atoll_param_type t) {
    return t == ATOLL_PARAM_FLOAT || t == ATOLL_PARAM_INT || t == ATOLL_PARAM_BOOL || t == ATOLL_PARAM_ENUM;
}

bool same(const ParamDecl &d, const atoll_value &a, const atoll_value &b) {
    return d.type == ATOLL_PARAM_FLOAT ? a.f == b.f : a.i == b.i;
}

// sweep_values are doubles whatever the type; integers and enum indices are whole numbers.
atoll_value from_double(const ParamDecl &d, double v) {
    atoll_value out{};
    if (d.type == ATOLL_PARAM_FLOAT) out.f = v;
    else out.i = static_cast<int64_t>(std::llround(v));
    return out;
}

// Every quality knob of the loaded plugins, at its reference, with no values to sweep yet.
std::vector<Axis> quality_knobs(const host::Engine &host) {
    std::vector<Axis> out;
    for (const auto *p : host.plugins())
        for (const auto *d : host.parameters(p->id))
            if (d->flags & ATOLL_PARAM_QUALITY_KNOB) out.push_back({p->id, d, {}, d->reference_value});
    return out;
}

std::string describe(const std::vector<Axis> &knobs) {
    if (knobs.empty()) return "none";
    std::string s;
    for (const auto &k : knobs) {
        std::string values;
        for (double v : k.decl->sweep_values)
            values += (values.empty() ? "" : ",") + params::to_string(*k.decl, from_double(*k.decl, v));
        s += (s.empty() ? "" : "; ") + k.name() + " (sweeps " + (values.empty() ? "nothing" : values) + ", reference " +
             params::to_string(*k.decl, k.reference) + ")";
    }
    return s;
}

// Every quality knob is an axis, so all of them appear in the CSV and are pinned in every row;
// --knob adds parameters or replaces the values of a knob.
std::vector<Axis> make_axes(const host::Engine &host, const std::vector<metrics::KnobSpec> &specs) {
    const auto knobs = quality_knobs(host);
    std::vector<Axis> axes = knobs;
    if (specs.empty())
        for (auto &a : axes)
            for (double v : a.decl->sweep_values) a.values.push_back(from_double(*a.decl, v));
    for (const auto &spec : specs) {
        // The plugin as written in the scene ("sky", an id) or as the CSV columns name it.
        Axis found{{}, nullptr, {}, {}};
        for (const auto *p : host.plugins())
            if (p->id == plugin::resolve_id(spec.plugin) || plugin::short_name(p->id) == spec.plugin)
                for (const auto *d : host.parameters(p->id))
                    if (d->name == spec.param) found = {p->id, d, {}, d->reference_value};
        const ParamDecl *decl = found.decl;
        if (!decl)
            throw std::runtime_error("--knob " + spec.full_name() +
                                     ": the scene's plugins have no such parameter; "
                                     "their quality knobs: " +
                                     describe(knobs));
        if (!is_scalar(decl->type))
            throw std::runtime_error("--knob " + spec.full_name() + ": a " + params::type_name(decl->type) +
                                     " cannot be swept; sweep a float, int, bool or enum parameter");
        auto it = std::find_if(axes.begin(), axes.end(), [&](const Axis &a) { return a.decl == decl; });
        if (it == axes.end()) it = axes.insert(axes.end(), found);
        else if (!it->values.empty())
            throw std::runtime_error("--knob " + spec.full_name() + " is given twice; list all its values in one");
        for (const auto &text : spec.values) {
            try {
                it->values.push_back(params::from_string(*decl, text));
            } catch (const params::ParamError &e) {
                throw std::runtime_error("--knob " + spec.full_name() + ": " + e.what());
            }
        }
        if (spec.reference) it->reference = it->values[*spec.reference];
        else if (!(decl->flags & ATOLL_PARAM_QUALITY_KNOB))
            throw std::runtime_error("--knob " + spec.full_name() +
                                     ": not a declared quality knob, so it has no "
                                     "reference value; mark one with ref:, e.g. --knob " +
                                     spec.full_name() + "=ref:" + spec.values[0] +
                                     (spec.values.size() > 1 ? "," + spec.values[1] : ""));
    }
    return axes;
}

struct Setting {
    std::vector<atoll_value> values; // one per axis
    bool reference = false;
    std::string label;
};

std::vector<Setting> make_settings(const std::vector<Axis> &axes, bool cartesian) {
    Setting ref;
    for (const auto &a : axes) ref.values.push_back(a.reference);
    std::vector<Setting> out{ref};
    out[0].reference = true;
    auto add = [&](Setting s) {
        for (const auto &o : out) {
            bool equal = true;
            for (size_t k = 0; k < axes.size(); ++k) equal = equal && same(*axes[k].decl, o.values[k], s.values[k]);
            if (equal) return;
        }
        out.push_back(std::move(s));
    };
    if (cartesian) {
        std::vector<size_t> counts;
        for (const auto &a : axes) counts.push_back(a.values.empty() ? 1 : a.values.size());
        for (const auto &index : metrics::cartesian(counts)) {
            Setting s = ref;
            for (size_t k = 0; k < axes.size(); ++k)
                if (!axes[k].values.empty()) s.values[k] = axes[k].values[index[k]];
            add(s);
        }
    } else {
        for (size_t k = 0; k < axes.size(); ++k)
            for (const auto &v : axes[k].values) {
                Setting s = ref;
                s.values[k] = v;
                add(s);
            }
    }
    for (auto &s : out) {
        for (size_t k = 0; k < axes.size(); ++k)
            if (!same(*axes[k].decl, s.values[k], ref.values[k]))
                s.label += (s.label.empty() ? "" : " ") + axes[k].decl->name + "=" +
                           params::to_string(*axes[k].decl, s.values[k]);
        if (s.label.empty()) s.label = "reference";
    }
    return out;
}

// The plot script reads sweep.csv by column number; the Pareto set goes in as a datablock,
// sorted by time so its line runs left to right.
std::string plot_script(const metrics::Table &t, const std::string &by, bool angle,
                        const std::vector<std::pair<double, double>> &front, const std::string &title) {
    auto col = [&](const std::string &name) { return std::to_string(t.column(name) + 1); };
    const std::string cost = by.substr(0, by.find('_'));
    const bool ratio = by.ends_with("_ratio");
    const std::string clock =
        cost == "gpu" ? "GPU time per frame from timer queries" : "frame time with the GPU drained";
    const std::string axis =
        ratio ? clock + " relative to the reference (geometric mean of the rounds; bars: 95% interval)"
              : clock + ", ms (median; bars: min to max)";
    std::string s = "# Written by `atoll sweep`; run `gnuplot sweep.gp` in this folder to redraw sweep.png.\n"
                    "set datafile separator ','\n"
                    "set terminal pngcairo size 960,600 noenhanced font 'sans,10'\n"
                    "set output 'sweep.png'\n"
                    "set title '" +
                    title +
                    "'\n"
                    "set xlabel '" +
                    axis +
                    "'\n"
                    "set ylabel '" +
                    std::string(angle ? "mean angular error against the reference, interior, degrees"
                                      : "RMSE against the reference (linear RGB)") +
                    "'\n"
                    "set grid\nset key top right opaque box\n"
                    "set offsets graph 0.08, graph 0.25, graph 0.12, graph 0.04\n"
                    "$pareto << EOD\n";
    for (const auto &[x, y] : front) s += metrics::format_number(x) + "," + metrics::format_number(y) + "\n";
    const std::string x = col(by), e = col(angle ? "angle_interior_mean_deg" : "rmse");
    s += "EOD\nplot 'sweep.csv' every ::1 using " + x + ":" + e + ":" + col(ratio ? by + "_low" : cost + "_ms_min") +
         ":" + col(ratio ? by + "_high" : cost + "_ms_max") +
         " with xerrorbars pt 7 ps 1.2 lc rgb '#3060a0' title 'setting', \\\n"
         "     '' every ::1 using " +
         x + ":" + e + ":(stringcolumn(" + col("label") +
         ")) with labels left offset char 1,char 0.7 font ',8' notitle, \\\n"
         "     $pareto using 1:2 with linespoints lw 2 pt 6 ps 2.4 lc rgb '#d03020' title 'Pareto set'\n";
    return s;
}

// The second plot of a sweep in motion: temporal error against the same time as sweep.png.
std::string temporal_plot_script(const metrics::Table &t, const std::string &by, const std::string &title) {
    auto col = [&](const std::string &name) { return std::to_string(t.column(name) + 1); };
    const std::string x = col(by), y = col("temporal_mean");
    return "# Written by `atoll sweep --time-step`; run `gnuplot temporal.gp` in this folder to redraw temporal.png.\n"
           "set datafile separator ','\n"
           "set terminal pngcairo size 960,480 noenhanced font 'sans,10'\n"
           "set output 'temporal.png'\n"
           "set title '" +
           title +
           "'\n"
           "set xlabel '" +
           std::string(by.ends_with("_ratio") ? "time relative to the reference" : "time, ms") +
           "'\n"
           "set ylabel 'temporal error, mean (bars: up to the largest jump)'\n"
           "set grid\nset key top right opaque box\n"
           "set offsets graph 0.08, graph 0.25, graph 0.12, graph 0.04\n"
           "plot 'sweep.csv' every ::1 using " +
           x + ":" + y + ":" + y + ":" + col("max_jump") +
           " with yerrorbars pt 7 ps 1.2 lc rgb '#208040' title 'setting', \\\n"
           "     '' every ::1 using " +
           x + ":" + y + ":(stringcolumn(" + col("label") +
           ")) with labels left offset char 1,char 0.7 font ',8' notitle\n";
}

void write_text(const fs::path &path, const std::string &text) {
    const fs::path tmp = path.string() + ".tmp";
    {
        std::ofstream out(tmp);
        out << text;
        if (!out.flush()) throw std::runtime_error("cannot write " + tmp.string() + "; check the folder is writable");
    }
    fs::rename(tmp, path);
}

double number(const metrics::Table &t, size_t row, const std::string &column) {
    return std::strtod(t.at(row, column).c_str(), nullptr); // "nan" and "inf" read back as such
}

// Fills the table's pareto column from its `by` time column (with its interval when `by` is a
// ratio with _low and _high columns) and its error; the front's (time, error), for the plot.
std::vector<std::pair<double, double>> mark_pareto(metrics::Table &t, const std::string &by, bool angle) {
    const bool interval = by.ends_with("_ratio");
    const std::string error = angle ? "angle_interior_mean_deg" : "rmse";
    std::vector<metrics::TimedPoint> points;
    for (size_t r = 0; r < t.rows.size(); ++r) {
        const double x = number(t, r, by), e = number(t, r, error);
        points.push_back(interval ? metrics::TimedPoint{number(t, r, by + "_low"), number(t, r, by + "_high"), e}
                                  : metrics::TimedPoint{x, x, e});
    }
    const auto pareto = metrics::pareto_front(points);
    std::vector<std::pair<double, double>> front;
    for (size_t r = 0; r < t.rows.size(); ++r) {
        t.rows[r][t.column("pareto")] = pareto[r] ? "1" : "0";
        if (pareto[r]) front.emplace_back(number(t, r, by), points[r].error);
    }
    return front;
}

// sweep.csv, sweep.gp and (unless no_plot) sweep.png in `dir`; the Pareto set is the rows
// marked in the table's pareto column, at (by, error).
int write_sweep(const fs::path &dir, const metrics::Table &t, const std::string &by, bool angle,
                const std::vector<std::pair<double, double>> &front_points, std::string title, bool no_plot) {
    fs::create_directories(dir);
    write_text(dir / "sweep.csv", metrics::to_csv(t));
    auto front = front_points;
    std::sort(front.begin(), front.end());
    std::replace(title.begin(), title.end(), '\'', '"'); // gnuplot's single-quoted string
    write_text(dir / "sweep.gp", plot_script(t, by, angle, front, title));
    const bool temporal = std::find(t.header.begin(), t.header.end(), "temporal_mean") != t.header.end();
    if (temporal) {
        std::string temporal_title = title;
        if (const auto at = temporal_title.find(": error against"); at != std::string::npos)
            temporal_title.insert(at + 2, "temporal ");
        write_text(dir / "temporal.gp", temporal_plot_script(t, by, temporal_title));
    }
    std::printf("wrote %s\n", (dir / "sweep.csv").string().c_str());
    if (no_plot) return 0;
    if (!on_path("gnuplot"))
        throw std::runtime_error("gnuplot is not on PATH, so " + (dir / "sweep.png").string() + " was not drawn; " +
                                 (dir / "sweep.csv").string() +
                                 " and sweep.gp are written: install gnuplot "
                                 "(apt-get install gnuplot-nox) and run `gnuplot sweep.gp` in " +
                                 dir.string() + ", or pass --no-plot");
    for (const std::string plot : {"sweep", "temporal"}) {
        if (plot == "temporal" && !temporal) continue;
        const int status = std::system(("cd " + shell_quote(dir.string()) + " && gnuplot " + plot + ".gp").c_str());
        if (status != 0)
            throw std::runtime_error("gnuplot failed on " + (dir / (plot + ".gp")).string() + " (status " +
                                     std::to_string(status) + ", its messages are above); sweep.csv is written");
        std::printf("wrote %s\n", (dir / (plot + ".png")).string().c_str());
    }
    return 0;
}

// --merge: the shards' rows in setting order, under the union of their columns (a setting may
// add or cull a pass), with the Pareto set of them all.
int merge_sweeps(const Options &o) {
    if (o.output.empty()) throw UsageError("--merge needs -o DIR for the merged sweep.csv");
    if (!o.scene.empty()) throw UsageError("--merge joins sweeps already run; it takes no SCENE");
    std::vector<std::string> header;
    std::vector<std::pair<std::string, metrics::Table>> parts;
    for (const auto &dir : o.merge) {
        const fs::path file = fs::path(dir) / "sweep.csv";
        std::ifstream in(file);
        if (!in) throw std::runtime_error(file.string() + ": no such file; pass the folders the shards wrote with -o");
        std::stringstream text;
        text << in.rdbuf();
        try {
            parts.emplace_back(file.string(), metrics::parse_csv(text.str()));
        } catch (const metrics::TableError &e) {
            throw std::runtime_error(file.string() + ": " + e.what());
        }
        for (const auto &h : parts.back().second.header)
            if (std::find(header.begin(), header.end(), h) == header.end()) header.push_back(h);
    }
    // What every row must agree on, or the rows are not one sweep.
    std::vector<std::string> same_everywhere = {"width", "height", "frames", "data_range", "pareto_by"};
    for (const char *c : {"time_step", "flicker_threshold"})
        if (std::find(header.begin(), header.end(), c) != header.end()) same_everywhere.emplace_back(c);
    const auto knob_end = std::find(header.begin(), header.end(), "setting");
    if (knob_end == header.end())
        throw std::runtime_error(parts.front().first + ": no 'setting' column; only sweeps written with --shard merge");
    const std::vector<std::string> knobs(header.begin(), knob_end);
    std::map<long, std::pair<std::string, std::vector<std::string>>> rows; // setting -> (file, row in header order)
    std::map<std::string, std::string> agreed;
    for (const auto &[file, t] : parts) {
        if (std::vector<std::string>(t.header.begin(), std::find(t.header.begin(), t.header.end(), "setting")) != knobs)
            throw std::runtime_error(file + ": sweeps other knobs than " + parts.front().first +
                                     "; merge shards of one sweep (the same SCENE and --knob options)");
        for (size_t r = 0; r < t.rows.size(); ++r) {
            for (const auto &c : same_everywhere) {
                const auto &v = t.at(r, c);
                auto [it, fresh] = agreed.emplace(c, v);
                if (!fresh && it->second != v)
                    throw std::runtime_error(
                        file + ": " + c + " is " + v + " where another shard has " + it->second +
                        "; run every shard with the same --size, --frames, --data-range, --cost, --time-step and "
                        "--flicker-threshold");
            }
            const long k = std::strtol(t.at(r, "setting").c_str(), nullptr, 10);
            std::vector<std::string> row;
            for (const auto &h : header) {
                const auto at = std::find(t.header.begin(), t.header.end(), h);
                row.push_back(at == t.header.end() ? "" : t.rows[r][size_t(at - t.header.begin())]);
            }
            if (!rows.emplace(k, std::make_pair(file, std::move(row))).second)
                throw std::runtime_error("setting " + std::to_string(k) + " is in both " + rows[k].first + " and " +
                                         file + "; merge each shard once");
        }
    }
    std::string missing;
    long expected = 0;
    for (const auto &[k, _] : rows) {
        for (; expected < k; ++expected) missing += (missing.empty() ? "" : ", ") + std::to_string(expected);
        expected = k + 1;
    }
    if (rows.empty() || rows.begin()->first != 0 || !missing.empty())
        throw std::runtime_error("the shards hold no row for setting(s) " +
                                 (missing.empty() ? std::string("0") : missing) +
                                 "; merge the folders of every shard K/N, K = 1..N");

    metrics::Table t;
    t.header = header;
    for (auto &[_, r] : rows) t.rows.push_back(std::move(r.second));
    const std::string by = agreed["pareto_by"];
    const std::string cost = by.substr(0, by.find('_'));
    const bool angle = std::find(header.begin(), header.end(), "angle_interior_mean_deg") != header.end();
    const auto front = mark_pareto(t, by, angle);
    std::printf("merged %zu settings from %zu shards\n", t.rows.size(), parts.size());
    return write_sweep(
        o.output, t, by, angle, front,
        "merged sweep (" + std::to_string(parts.size()) + " shards): error against " +
            (cost == "gpu" ? "GPU" : "frame") + " time" +
            (by.ends_with("_ratio") ? " relative to the reference" : " (median of " + agreed["frames"] + " frames)") +
            ", " + agreed["width"] + "x" + agreed["height"],
        o.no_plot);
}

// What a sweep measures and how: read from the options before any host exists, so a usage
// mistake is reported without loading the scene, then completed with the settings the loaded
// plugins' knobs give (choose_settings).
struct Plan {
    std::string cost = "frame"; // what the Pareto set and the plot use as time
    bool angle = false;         // --metric angle
    uint32_t frames = 5;
    // Rounds of one reference frame and one setting frame each, for the time ratio; 0: none.
    uint32_t rounds = 5;
    double range = 1;
    double time = 0;
    // --time-step: frame k of each setting at time + k * time_step, every frame read back and
    // compared with the reference's frame k for the temporal error.
    std::optional<double> time_step;
    double flicker_threshold = 0.01;
    bool by_preset = false;
    std::vector<metrics::KnobSpec> specs;
    std::vector<Axis> axes;
    std::vector<Setting> settings;
    // Shard K of N runs settings K-1, K-1+N, ...; every shard renders the reference (setting
    // 0), which the errors are measured against, and only shard 1 writes its row.
    uint32_t shard = 1, shards = 1;
    bool mine(size_t k) const { return k % shards == shard - 1; }
};

Plan plan_options(const Options &o) {
    Plan p;
    if (o.scene.empty()) throw UsageError("SCENE is required (or --merge DIR... to join shards)");
    p.cost = o.cost.empty() ? "frame" : o.cost;
    if (p.cost != "frame" && p.cost != "gpu")
        throw UsageError("--cost expects frame (wall time with the GPU drained) or gpu (timer queries), got '" +
                         o.cost + "'");
    for (const auto &k : o.knobs) {
        try {
            p.specs.push_back(metrics::parse_knob(k));
        } catch (const metrics::HarnessError &e) {
            throw UsageError(e.what());
        }
    }
    const std::string metric = o.metric.empty() ? "rgb" : o.metric;
    if (metric != "rgb" && metric != "angle")
        throw UsageError("--metric expects rgb (RMSE, PSNR, SSIM of the colours) or angle (RGB read as vectors: "
                         "angular error in degrees, interior and border apart by the reference's alpha), got '" +
                         o.metric + "'");
    p.angle = metric == "angle";
    p.frames = o.frames.value_or(5);
    p.range = o.data_range.value_or(1.0);
    p.time_step = o.time_step;
    p.rounds = o.rounds.value_or(5);
    if (p.rounds == 1)
        throw UsageError("--rounds 1 gives a ratio without an interval; pass --rounds 2 or more (or 0 for none)");
    p.flicker_threshold = o.flicker_threshold.value_or(0.01);
    if (o.flicker_threshold && !p.time_step)
        throw UsageError("--flicker-threshold needs --time-step DT: flicker is measured over frames in motion");
    if (p.time_step && p.frames < 3)
        throw UsageError("--time-step measures motion over the frames of each setting; pass --frames 3 or more "
                         "(flicker compares three frames)");
    // --presets: one row per preset of the scene, measured against the one named "ultra".
    p.by_preset = o.sweep_presets;
    if (p.by_preset && !p.specs.empty()) throw UsageError("--presets sweeps the scene's presets; it takes no --knob");
    std::tie(p.shard, p.shards) = o.shard.value_or(std::pair<uint32_t, uint32_t>{1, 1});
    return p;
}

void choose_settings(Plan &p, const Options &o, LoadedScene &s) {
    auto &host = *s.host;
    p.time = o.time.value_or(s.scene.time);
    const auto &out = host.settings();
    if (out.width < 11 || out.height < 11)
        throw UsageError("sweep renders " + std::to_string(out.width) + "x" + std::to_string(out.height) +
                         ", smaller than SSIM's 11x11 window; pass --size of at least 11x11");
    if (!p.by_preset) p.axes = make_axes(host, p.specs);
    if (p.axes.empty() && !p.by_preset)
        throw std::runtime_error(s.scene.path + ": no plugin of this scene declares a quality knob; sweep a "
                                                "parameter with --knob plugin.param=ref:v1,v2");
    for (const auto &a : p.axes)
        if (const auto set = host.parameter(a.plugin, a.decl->name); !same(*a.decl, set, a.reference))
            std::fprintf(stderr,
                         "atoll: note: the scene sets %s to %s; every row uses the reference %s unless it "
                         "sweeps that knob (pin it with --knob %s=ref:%s)\n",
                         a.name().c_str(), params::to_string(*a.decl, set).c_str(),
                         params::to_string(*a.decl, a.reference).c_str(), a.name().c_str(),
                         params::to_string(*a.decl, set).c_str());
    if (!p.by_preset) {
        p.settings = make_settings(p.axes, !p.specs.empty());
        return;
    }
    const auto &presets = s.scene.presets;
    std::string names;
    for (const auto &preset : presets) names += (names.empty() ? "" : ", ") + preset.name;
    if (std::none_of(presets.begin(), presets.end(), [](const auto &preset) { return preset.name == "ultra"; }))
        throw std::runtime_error(s.scene.path +
                                 ": --presets measures every preset against the one named "
                                 "\"ultra\"; the scene's presets: " +
                                 (names.empty() ? "none" : names));
    p.settings.push_back({{}, true, "ultra"});
    for (const auto &preset : presets)
        if (preset.name != "ultra") p.settings.push_back({{}, false, preset.name});
}

// One measured setting.
struct Row {
    size_t setting = 0; // index into Plan::settings
    cli::Measurement m;
    metrics::Comparison error;
    metrics::NonFinite bad;
    metrics::AngularError angle;
    metrics::TemporalError temporal; // --time-step only
    metrics::RatioInterval ratio;    // --rounds only: time against the reference's
};

double cost_ms(const Plan &p, const TimedFrame &f) {
    if (p.cost != "gpu") return f.wall_ms;
    double sum = 0;
    for (const auto &pass : f.stats.passes) sum += pass.gpu_ms;
    return sum;
}

// The reference in a host of its own on the same context, so the rounds switch no parameter
// (a switch would bill reallocations and recompiles to the frame after it).
struct TimingReference {
    std::unique_ptr<host::Engine> host;
    uint64_t frame = 0;
};

TimingReference timing_reference(const Plan &p, const Options &o, LoadedScene &s) {
    TimingReference r{make_host(o, s.scene, PassClock::timer_queries), 0};
    if (p.by_preset) r.host->apply_preset(s.scene, "ultra");
    for (const auto &a : p.axes) r.host->set_parameter(a.plugin, a.decl->name, a.reference);
    timed_frame(*r.host, p.time, r.frame++); // warm-up
    return r;
}

// p.rounds rounds of one frame of the reference and one of the setting, in alternating order
// (so drift within a round hits both), round r at time + (r + 1) * time_step on both hosts.
metrics::RatioInterval time_rounds(const Plan &p, host::Engine &host, TimingReference &ref) {
    std::vector<double> setting_ms, reference_ms;
    uint64_t frame = p.frames + 1;
    // The reference's host sat idle through the setting's frames: one frame of each, untimed.
    timed_frame(*ref.host, p.time, ref.frame++);
    timed_frame(host, p.time, frame++);
    for (uint32_t r = 0; r < p.rounds; ++r) {
        const double t = p.time + (r + 1) * p.time_step.value_or(0.0);
        auto reference = [&] { reference_ms.push_back(cost_ms(p, timed_frame(*ref.host, t, ref.frame++))); };
        auto setting = [&] { setting_ms.push_back(cost_ms(p, timed_frame(host, t, frame++))); };
        if (r % 2 == 0) reference(), setting();
        else setting(), reference();
    }
    return metrics::ratio_interval(setting_ms, reference_ms);
}

std::string summary(const Plan &p, const Row &row) {
    const auto num = metrics::format_number;
    return num(metrics::spread(row.m.wall_ms).median) + " ms frame, " + num(metrics::spread(row.m.gpu_ms).median) +
           " ms GPU, " +
           (p.angle
                ? "angle interior " + num(row.angle.interior.mean_deg) + " deg, border " +
                      num(row.angle.border.mean_deg) + " deg"
                : "RMSE " + num(row.error.rmse) + ", SSIM " + num(row.error.ssim) + ", FLIP " + num(row.error.flip));
}

// One warm-up frame (graph compile, first allocations, the driver's lazy shader compiles),
// dropped, then p.frames measured ones, frame k at time + k * time_step
// (at time when there is no time step). In motion every frame is read back after its time is
// taken and added to the temporal error against `reference` (the reference's own frames,
// filled when this is the reference); `frames` keeps them for the images of the worst jump.
// Returns the last frame.
image::Image render_sequence(const Plan &p, host::Engine &host, Row &row, std::vector<image::Image> &reference,
                             std::vector<image::Image> *frames) {
    const double dt = p.time_step.value_or(0.0);
    timed_frame(host, p.time, 0);
    metrics::TemporalAccumulator temporal(p.flicker_threshold);
    const bool filling = reference.empty();
    image::Image last;
    for (uint32_t k = 1; k <= p.frames; ++k) {
        row.m.add(timed_frame(host, p.time + k * dt, k));
        if (!p.time_step && k < p.frames) continue;
        last = host.read_resource(host.output_resource());
        if (!p.time_step) break;
        if (filling) reference.push_back(last);
        temporal.add(last, reference[k - 1]);
        if (frames) frames->push_back(last);
    }
    if (p.time_step) row.temporal = temporal.result();
    return last;
}

std::string frame_image(size_t setting, uint64_t frame) {
    return "setting-" + std::to_string(setting) + "-frame-" + std::to_string(frame) + ".png";
}

// Renders every setting of this shard (and the reference), in setting order; the rows of this
// shard's settings.
std::vector<Row> measure_settings(const Plan &p, const Options &o, LoadedScene &s) {
    auto &host = *s.host;
    std::optional<metrics::HostSnapshot> start; // what each preset is applied over
    if (p.by_preset) start.emplace(host);
    std::vector<size_t> run;
    for (size_t k = 0; k < p.settings.size(); ++k)
        if (k == 0 || p.mine(k)) run.push_back(k);
    std::vector<Row> rows;
    image::Image reference;
    std::vector<image::Image> reference_frames; // in motion: the reference's sequence
    std::vector<uint64_t> strip_frames;         // the reference frames the images of worst jumps need
    const fs::path images = fs::path(o.output) / "images";
    std::optional<TimingReference> timing;
    if (p.rounds) timing.emplace(timing_reference(p, o, s));
    Progress progress("sweep", run.size());
    for (size_t step = 0; step < run.size(); ++step) {
        const size_t k = run[step];
        progress.start(step, p.settings[k].label);
        if (p.by_preset) {
            start->restore(host);
            host.apply_preset(s.scene, p.settings[k].label);
        }
        for (size_t a = 0; a < p.axes.size(); ++a)
            host.set_parameter(p.axes[a].plugin, p.axes[a].decl->name, p.settings[k].values[a]);
        Row row;
        row.setting = k;
        std::vector<image::Image> frames;
        const auto image = render_sequence(p, host, row, reference_frames, o.images && p.time_step ? &frames : nullptr);
        if (timing) row.ratio = time_rounds(p, host, *timing);
        if (timing && k == 0) {
            // The reference's ratio is 1 by definition; measured against its twin host it shows
            // the noise of the rounds, which every other setting's interval holds already.
            const auto num = metrics::format_number;
            std::printf("the reference against its twin host: %s (%s..%s) in %u rounds, the noise of this machine\n",
                        num(row.ratio.ratio).c_str(), num(row.ratio.low).c_str(), num(row.ratio.high).c_str(),
                        row.ratio.rounds);
            row.ratio = {1, 1, 1, row.ratio.rounds};
        }
        if (k == 0) reference = image;
        if (o.images && p.mine(k)) {
            fs::create_directories(images);
            image::write_image((images / ("setting-" + std::to_string(k) + ".png")).string(), image);
            // The frames around the worst jump: before it, the jump, after it (frame numbers from 1).
            if (p.time_step && k != 0 && row.temporal.max_jump > 0)
                for (uint64_t f = row.temporal.max_jump_frame; f <= row.temporal.max_jump_frame + 2; ++f)
                    if (f >= 1 && f <= frames.size()) {
                        image::write_image((images / frame_image(k, f)).string(), frames[f - 1]);
                        if (std::find(strip_frames.begin(), strip_frames.end(), f) == strip_frames.end())
                            strip_frames.push_back(f);
                    }
        }
        row.error = metrics::compare(image, reference, p.range);
        row.bad = metrics::count_non_finite(image);
        if (p.angle) {
            try {
                row.angle = metrics::angular_error(image, reference);
            } catch (const metrics::MetricError &e) {
                throw std::runtime_error("--metric angle on " + host.output_resource() + ": " + e.what());
            }
        }
        if (k == 0 && (row.bad.nan_pixels || row.bad.inf_pixels))
            std::fprintf(stderr,
                         "atoll: warning: the reference holds %llu NaN and %llu Inf pixels, so every error "
                         "is nan; run atoll stress on the scene\n",
                         static_cast<unsigned long long>(row.bad.nan_pixels),
                         static_cast<unsigned long long>(row.bad.inf_pixels));
        progress.finish(summary(p, row));
        if (p.mine(k)) rows.push_back(std::move(row));
    }
    for (uint64_t f : strip_frames) image::write_image((images / frame_image(0, f)).string(), reference_frames[f - 1]);
    return rows;
}

// The time the Pareto set and the plot use: the ratio to the reference when timed in rounds.
std::string pareto_by(const Plan &p) { return p.cost + (p.rounds ? "_ratio" : "_ms_median"); }

// Every row, its pareto column still to be marked (mark_pareto).
metrics::Table sweep_table(const Plan &p, const std::vector<Row> &rows, uint32_t width, uint32_t height) {
    // Passes in first-appearance order over all rows: a setting may cull or add a pass.
    std::vector<std::string> passes;
    for (const auto &r : rows)
        for (const auto &pass : r.m.passes)
            if (std::find(passes.begin(), passes.end(), pass.name) == passes.end()) passes.push_back(pass.name);
    metrics::Table t;
    for (const auto &a : p.axes) t.header.push_back(a.name());
    for (const char *c :
         {"setting",      "label",      "reference",     "width",      "height",     "frames",          "gpu_ms_median",
          "gpu_ms_min",   "gpu_ms_max", "cpu_ms_median", "cpu_ms_min", "cpu_ms_max", "frame_ms_median", "frame_ms_min",
          "frame_ms_max", "rmse",       "psnr_db",       "ssim",       "flip",       "data_range",      "nan_pixels",
          "inf_pixels",   "pareto",     "pareto_by"})
        t.header.emplace_back(c);
    if (p.rounds)
        for (const char *c : {"_ratio", "_ratio_low", "_ratio_high"}) t.header.push_back(p.cost + c);
    if (p.rounds) t.header.emplace_back("rounds");
    if (p.time_step)
        for (const char *c : {"time_step", "temporal_mean", "temporal_p99", "max_jump", "max_jump_frame",
                              "flicker_share", "flicker_threshold"})
            t.header.emplace_back(c);
    if (p.angle)
        for (const char *c : {"angle_interior_mean_deg", "angle_interior_max_deg", "angle_interior_pixels",
                              "angle_border_mean_deg", "angle_border_max_deg", "angle_border_pixels"})
            t.header.emplace_back(c);
    for (const auto &pass : passes)
        for (const char *c : {"gpu_ms_median", "gpu_ms_min", "gpu_ms_max", "cpu_ms_median", "cpu_ms_min", "cpu_ms_max"})
            t.header.push_back(pass + ":" + c);
    const auto num = metrics::format_number;
    for (size_t k = 0; k < rows.size(); ++k) {
        const auto &r = rows[k];
        std::vector<std::string> f;
        auto add_spread = [&](const std::vector<double> &samples) {
            const auto sp = metrics::spread(samples);
            for (double v : {sp.median, sp.min, sp.max}) f.push_back(num(v));
        };
        const auto &setting = p.settings[r.setting];
        for (size_t a = 0; a < p.axes.size(); ++a) f.push_back(params::to_string(*p.axes[a].decl, setting.values[a]));
        f.push_back(std::to_string(r.setting));
        f.push_back(setting.label);
        f.push_back(setting.reference ? "1" : "0");
        f.push_back(std::to_string(width));
        f.push_back(std::to_string(height));
        f.push_back(std::to_string(p.frames));
        add_spread(r.m.gpu_ms);
        add_spread(r.m.cpu_ms);
        add_spread(r.m.wall_ms);
        for (double v : {r.error.rmse, r.error.psnr, r.error.ssim, r.error.flip, p.range}) f.push_back(num(v));
        f.push_back(std::to_string(r.bad.nan_pixels));
        f.push_back(std::to_string(r.bad.inf_pixels));
        f.push_back("0");
        f.push_back(pareto_by(p));
        if (p.rounds) {
            for (double v : {r.ratio.ratio, r.ratio.low, r.ratio.high}) f.push_back(num(v));
            f.push_back(std::to_string(r.ratio.rounds));
        }
        if (p.time_step) {
            const auto &e = r.temporal;
            for (double v : {*p.time_step, e.mean, e.p99, e.max_jump}) f.push_back(num(v));
            // The rendered frame's number (the first added is frame 1); 0 when no frame jumps.
            f.push_back(std::to_string(e.max_jump > 0 ? e.max_jump_frame + 1 : 0));
            for (double v : {e.flicker_share, e.flicker_threshold}) f.push_back(num(v));
        }
        if (p.angle)
            for (const auto *st : {&r.angle.interior, &r.angle.border}) {
                f.push_back(num(st->mean_deg));
                f.push_back(num(st->max_deg));
                f.push_back(std::to_string(st->pixels));
            }
        for (const auto &name : passes) {
            auto it = std::find_if(r.m.passes.begin(), r.m.passes.end(),
                                   [&](const PassSeries &pass) { return pass.name == name; });
            if (it == r.m.passes.end()) {
                f.insert(f.end(), 6, "");
                continue;
            }
            add_spread(it->gpu_ms);
            add_spread(it->cpu_ms);
        }
        t.rows.push_back(std::move(f));
    }
    return t;
}

void print_rows(const Plan &p, const std::vector<Row> &rows, const metrics::Table &t) {
    const auto num = metrics::format_number;
    std::printf("%-36s %10s %10s %10s %22s %10s %8s %5s %s\n", "setting", "frame ms", "GPU ms", "CPU ms",
                p.rounds ? "ratio (95% interval)" : "", p.angle ? "in. deg" : "RMSE", p.angle ? "bor. deg" : "SSIM",
                "NaN", "Pareto");
    for (size_t k = 0; k < rows.size(); ++k) {
        const auto &ratio = rows[k].ratio;
        const std::string interval =
            p.rounds ? num(ratio.ratio) + " (" + num(ratio.low) + ".." + num(ratio.high) + ")" : "";
        std::printf("%-36s %10s %10s %10s %22s %10s %8s %5llu %s\n", p.settings[rows[k].setting].label.c_str(),
                    num(metrics::spread(rows[k].m.wall_ms).median).c_str(),
                    num(metrics::spread(rows[k].m.gpu_ms).median).c_str(),
                    num(metrics::spread(rows[k].m.cpu_ms).median).c_str(), interval.c_str(),
                    num(p.angle ? rows[k].angle.interior.mean_deg : rows[k].error.rmse).c_str(),
                    num(p.angle ? rows[k].angle.border.mean_deg : rows[k].error.ssim).c_str(),
                    static_cast<unsigned long long>(rows[k].bad.nan_pixels), t.at(k, "pareto") == "1" ? "*" : "");
    }
    if (p.shards > 1)
        std::printf("shard %u/%u: %zu of %zu settings; join the shards with atoll sweep --merge DIR... -o OUT\n",
                    p.shard, p.shards, rows.size(), p.settings.size());
}

} // namespace

int cmd_sweep(const Options &o) {
    if (!o.merge.empty()) return merge_sweeps(o);
    Plan plan = plan_options(o);
    auto s = load_scene(o);
    choose_settings(plan, o, s);
    const auto rows = measure_settings(plan, o, s);

    const auto &out = s.host->settings();
    auto table = sweep_table(plan, rows, out.width, out.height);
    const auto front = mark_pareto(table, pareto_by(plan), plan.angle);
    const std::string clock = plan.cost == "gpu" ? "GPU" : "frame";
    const std::string title =
        fs::path(s.scene.path).filename().string() + ": error against " +
        (plan.rounds ? clock + " time relative to the reference (" + std::to_string(plan.rounds) + " rounds)"
                     : clock + " time (median of " + std::to_string(plan.frames) + " frames)") +
        ", " + std::to_string(out.width) + "x" + std::to_string(out.height) + ", " + s.context->renderer() +
        (plan.shards > 1 ? ", shard " + std::to_string(plan.shard) + "/" + std::to_string(plan.shards) : "");
    print_rows(plan, rows, table);
    return write_sweep(o.output, table, pareto_by(plan), plan.angle, front, title, o.no_plot);
}

} // namespace atl::cli

// bench: where a frame's time goes, and what measuring it costs.
#include "commands/commands.hpp"

#include "metrics/table.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

namespace atl::cli {

int cmd_bench(const Options &o) {
    const uint32_t frames = o.frames.value_or(20);
    auto s = load_scene(o, o.sync ? PassClock::sync : PassClock::timer_queries);
    // A second host that measures nothing renders the same scene on the same context; frames
    // alternate between the two (ABBA) so drift on a shared machine hits both alike.
    auto plain = make_host(o, s.scene, PassClock::none);
    const double t0 = o.time.value_or(s.scene.time), dt = o.time_step.value_or(0);
    Measurement with, without;
    timed_frame(*s.host, t0, 0);
    timed_frame(*plain, t0, 0);
    for (uint32_t k = 1; k <= frames; ++k) {
        const double t = t0 + k * dt;
        const bool measured_first = k % 2 == 1;
        if (measured_first) with.add(timed_frame(*s.host, t, k));
        without.add(timed_frame(*plain, t, k));
        if (!measured_first) with.add(timed_frame(*s.host, t, k));
    }
    const auto frame_with = metrics::spread(with.wall_ms), frame_without = metrics::spread(without.wall_ms);
    const double ratio = frame_with.median / frame_without.median;
    const auto &settings = s.host->settings();

    // Per-pass numbers come from one clock; say which, since they disagree on llvmpipe.
    const std::string clock = o.sync ? "sync" : "timer_queries";
    const bool llvmpipe = s.context->renderer().find("llvmpipe") != std::string::npos;
    const std::string clock_text = o.sync     ? "synchronised wall clock (glFinish around each pass)"
                                   : llvmpipe ? "GL timestamp queries (llvmpipe misattributes work between passes; "
                                                "--sync for the wall clock)"
                                              : "GL timestamp queries";
    auto per_pass = [&](const PassSeries &p) -> const std::vector<double> & { return o.sync ? p.wall_ms : p.gpu_ms; };
    const auto &per_frame = o.sync ? with.pass_wall_ms : with.gpu_ms;

    if (o.json) {
        nlohmann::ordered_json j;
        j["scene"] = s.scene.path;
        j["renderer"] = s.context->renderer();
        j["width"] = settings.width;
        j["height"] = settings.height;
        j["frames"] = frames;
        j["time"] = t0;
        j["time_step"] = dt;
        j["hold_camera"] = o.hold_camera;
        j["per_pass_clock"] = clock;
        j["per_pass_clock_description"] = clock_text;
        auto spread_json = [](const std::vector<double> &v) {
            const auto sp = metrics::spread(v);
            return nlohmann::ordered_json{{"median", sp.median}, {"min", sp.min}, {"max", sp.max}};
        };
        const char *key = o.sync ? "wall_ms" : "gpu_ms";
        j["passes"] = nlohmann::ordered_json::array();
        for (const auto &p : with.passes)
            j["passes"].push_back({{"name", p.name},
                                   {"plugin", p.plugin},
                                   {key, spread_json(per_pass(p))},
                                   {"cpu_ms", spread_json(p.cpu_ms)}});
        j["culled"] = with.culled;
        j[key] = spread_json(per_frame);
        j["cpu_ms"] = spread_json(with.cpu_ms);
        j["frame_ms"] = spread_json(without.wall_ms);
        j["fps"] = 1000.0 / frame_without.median;
        j["peak_transient_bytes"] = with.peak_transient_bytes;
        j[clock] = {{"frame_ms_with", frame_with.median}, {"frame_ms_without", frame_without.median}, {"ratio", ratio}};
        std::cout << j.dump(2) << "\n";
        return 0;
    }
    auto num = metrics::format_number;
    std::printf("%s, %ux%u, %u frames after 1 warm-up, on %s\n", s.scene.path.c_str(), settings.width, settings.height,
                frames, s.context->renderer().c_str());
    if (dt == 0) std::printf("scene time: %s s in every frame\n", num(t0).c_str());
    else
        std::printf("scene time: frame k at %s + k * %s s%s\n", num(t0).c_str(), num(dt).c_str(),
                    o.hold_camera ? ", the camera held at its pose at the first" : "");
    std::printf("per-pass times: %s\n", clock_text.c_str());
    const char *unit = o.sync ? "wall" : "GPU";
    std::printf("%-28s %-22s %7s ms %7s min %7s max %10s\n", "pass", "plugin", unit, unit, unit, "CPU ms");
    for (const auto &p : with.passes) {
        const auto g = metrics::spread(per_pass(p));
        std::printf("%-28s %-22s %10.3f %11.3f %11.3f %10.3f\n", p.name.c_str(), p.plugin.c_str(), g.median, g.min,
                    g.max, metrics::spread(p.cpu_ms).median);
    }
    const auto g = metrics::spread(per_frame);
    std::printf("%-28s %-22s %10.3f %11.3f %11.3f %10.3f\n", "total", "", g.median, g.min, g.max,
                metrics::spread(with.cpu_ms).median);
    std::printf("passes culled: %zu%s", with.culled.size(), with.culled.empty() ? "\n" : " (");
    for (size_t k = 0; k < with.culled.size(); ++k)
        std::printf("%s%s", with.culled[k].c_str(), k + 1 < with.culled.size() ? ", " : ")\n");
    std::printf("frame: %s ms median (%s..%s), %s frames per second (wall clock, GPU drained, per-pass timing off)\n",
                num(frame_without.median).c_str(), num(frame_without.min).c_str(), num(frame_without.max).c_str(),
                num(1000.0 / frame_without.median).c_str());
    std::printf("peak transient textures: %llu bytes (%.2f MiB)\n",
                static_cast<unsigned long long>(with.peak_transient_bytes),
                static_cast<double>(with.peak_transient_bytes) / (1024.0 * 1024.0));
    std::printf("%s: frame %s ms with, %s ms without: ratio %s\n",
                o.sync ? "glFinish around each pass" : "timer queries", num(frame_with.median).c_str(),
                num(frame_without.median).c_str(), num(ratio).c_str());
    return 0;
}

} // namespace atl::cli

// bench: where a frame's time goes, and what measuring it costs.
#include "commands/commands.hpp"

#include "metrics/table.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

namespace atl::cli {

int cmd_bench(const Options &o) {
    const uint32_t frames = o.frames.value_or(20);
    auto s = open_session(o);
    // A second host without timer queries on the same context renders the same scene; frames
    // alternate between the two (ABBA) so drift on a shared machine hits both alike.
    auto untimed = make_host(o, s.scene, PassClock::none);
    const double time = o.time.value_or(s.scene.time);
    Measurement with, without;
    timed_frame(*s.host, time, 0);
    timed_frame(*untimed, time, 0);
    for (uint32_t k = 0; k < frames; ++k) {
        const bool timed_first = k % 2 == 0;
        if (timed_first) with.add(timed_frame(*s.host, time, k + 1));
        without.add(timed_frame(*untimed, time, k + 1));
        if (!timed_first) with.add(timed_frame(*s.host, time, k + 1));
    }
    const auto frame_with = metrics::spread(with.wall_ms), frame_without = metrics::spread(without.wall_ms);
    const double ratio = frame_with.median / frame_without.median;
    const auto &settings = s.host->settings();

    if (o.json) {
        nlohmann::ordered_json j;
        j["scene"] = s.scene.path;
        j["renderer"] = s.context->renderer();
        j["width"] = settings.width;
        j["height"] = settings.height;
        j["frames"] = frames;
        auto spread_json = [](const std::vector<double> &v) {
            const auto sp = metrics::spread(v);
            return nlohmann::ordered_json{{"median", sp.median}, {"min", sp.min}, {"max", sp.max}};
        };
        j["passes"] = nlohmann::ordered_json::array();
        for (const auto &p : with.passes)
            j["passes"].push_back({{"name", p.name}, {"plugin", p.plugin}, {"gpu_ms", spread_json(p.gpu_ms)},
                                   {"cpu_ms", spread_json(p.cpu_ms)}});
        j["culled"] = with.culled;
        j["gpu_ms"] = spread_json(with.gpu_ms);
        j["cpu_ms"] = spread_json(with.cpu_ms);
        j["frame_ms"] = spread_json(without.wall_ms);
        j["fps"] = 1000.0 / frame_without.median;
        j["peak_transient_bytes"] = with.peak_transient_bytes;
        j["timer_queries"] = {{"frame_ms_with", frame_with.median}, {"frame_ms_without", frame_without.median},
                              {"ratio", ratio}};
        std::cout << j.dump(2) << "\n";
        return 0;
    }
    auto num = metrics::format_number;
    std::printf("%s, %ux%u, %u frames after 1 warm-up, on %s\n", s.scene.path.c_str(), settings.width,
                settings.height, frames, s.context->renderer().c_str());
    std::printf("%-28s %-22s %10s %10s %10s %10s\n", "pass", "plugin", "GPU ms", "GPU min", "GPU max", "CPU ms");
    for (const auto &p : with.passes) {
        const auto g = metrics::spread(p.gpu_ms);
        std::printf("%-28s %-22s %10.3f %10.3f %10.3f %10.3f\n", p.name.c_str(), p.plugin.c_str(), g.median, g.min,
                    g.max, metrics::spread(p.cpu_ms).median);
    }
    const auto g = metrics::spread(with.gpu_ms);
    std::printf("%-28s %-22s %10.3f %10.3f %10.3f %10.3f\n", "total", "", g.median, g.min, g.max,
                metrics::spread(with.cpu_ms).median);
    std::printf("passes culled: %zu%s", with.culled.size(), with.culled.empty() ? "\n" : " (");
    for (size_t k = 0; k < with.culled.size(); ++k)
        std::printf("%s%s", with.culled[k].c_str(), k + 1 < with.culled.size() ? ", " : ")\n");
    std::printf("frame: %s ms median (%s..%s), %s frames per second (GPU drained, no timer queries)\n",
                num(frame_without.median).c_str(), num(frame_without.min).c_str(), num(frame_without.max).c_str(),
                num(1000.0 / frame_without.median).c_str());
    std::printf("peak transient textures: %llu bytes (%.2f MiB)\n",
                static_cast<unsigned long long>(with.peak_transient_bytes),
                static_cast<double>(with.peak_transient_bytes) / (1024.0 * 1024.0));
    std::printf("timer queries: frame %s ms with, %s ms without: ratio %s\n", num(frame_with.median).c_str(),
                num(frame_without.median).c_str(), num(ratio).c_str());
    return 0;
}

} // namespace atl::cli

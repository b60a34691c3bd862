#include "metrics/stress_run.hpp"

#include "metrics/image_metrics.hpp"
#include "metrics/table.hpp"
#include "metrics/temporal.hpp"
#include "plugin/plugin_library.hpp"

namespace atl::metrics {

HostSnapshot::HostSnapshot(const host::Engine &host) : settings_(host.settings()) {
    for (const auto *p : host.plugins()) {
        Plugin s{p->id, host.enabled(p->id), {}, host.entities_json(p->id)};
        for (const auto *d : host.parameters(p->id))
            s.params.emplace_back(d->name, host.parameter_json(p->id, d->name));
        plugins_.push_back(std::move(s));
    }
}

void HostSnapshot::restore(host::Engine &host) const {
    for (const auto &p : plugins_) {
        for (const auto &[name, value] : p.params) host.set_parameter_json(p.id, name, value);
        host.set_entities_json(p.id, p.entities);
        host.set_enabled(p.id, p.enabled);
    }
    host.settings() = settings_;
}

namespace {

// A key names the case's own plugin's parameter, or another's as "plugin.param".
std::pair<std::string, std::string> owner_and_name(const StressCase &c, const std::string &key) {
    const auto dot = key.rfind('.');
    if (dot == std::string::npos) return {c.plugin, key};
    return {key.substr(0, dot), key.substr(dot + 1)};
}

void set_values(host::Engine &host, const StressCase &c, const nlohmann::ordered_json &set,
                const nlohmann::ordered_json &every) {
    for (const auto &[key, value] : set.items()) {
        const auto [owner, name] = owner_and_name(c, key);
        host.set_parameter_json(owner, name, value); // throws the host's message naming what exists
    }
    // Entities of the case's own plugin: every one of a kind the scene has.
    for (const auto &[kind, values] : every.items())
        for (const auto &e : host.entity_kind(c.plugin, kind).entities())
            for (const auto &[param, value] : values.items())
                host.set_entity_parameter_json(c.plugin, kind, e.name, param, value);
}

void apply(host::Engine &host, const StressCase &c) {
    if (c.size) std::tie(host.settings().width, host.settings().height) = *c.size;
    if (c.camera) host.settings().camera = *c.camera;
    if (c.alone)
        for (const auto *p : host.plugins())
            if (plugin::short_name(p->id) != plugin::short_name(c.plugin)) host.set_enabled(p->id, false);
    set_values(host, c, c.set, c.every);
    for (const auto &[kind, list] : c.add.items())
        for (const auto &item : list) {
            const uint64_t count = item.value("count", uint64_t(1));
            for (uint64_t k = 0; k < count; ++k) {
                const std::string name = item["name"].get<std::string>() + (count > 1 ? std::to_string(k) : "");
                host.add_entity(c.plugin, kind, name);
                for (const auto &[param, value] : item.items())
                    if (param != "name" && param != "count")
                        host.set_entity_parameter_json(c.plugin, kind, name, param, value);
            }
        }
}

} // namespace

StressOutcome run_stress_case(host::Engine &host, const StressCase &c, double time, uint64_t frame) {
    NonFinite bad;
    const auto &m = c.motion;
    TemporalError motion;
    try {
        apply(host, c);
        // In motion: frame k with the values a fraction k / (frames - 1) of the way, every frame
        // checked; the steps between frames are the temporal error against a still black sequence.
        const uint32_t frames = m.frames ? m.frames : 1;
        TemporalAccumulator steps;
        for (uint32_t k = 0; k < frames; ++k) {
            if (m.frames) {
                const double t = double(k) / double(frames - 1);
                set_values(host, c, lerp_json(m.from_set, m.to_set, t), lerp_json(m.from_every, m.to_every, t));
                if (m.from_camera) host.settings().camera = lerp_camera(*m.from_camera, *m.to_camera, t);
            }
            host.render_frame(time + k * m.time_step, frame + k);
            const auto image = host.read_resource(host.output_resource());
            const auto b = count_non_finite(image);
            bad.nan_pixels = std::max(bad.nan_pixels, b.nan_pixels);
            bad.inf_pixels = std::max(bad.inf_pixels, b.inf_pixels);
            bad.max_abs = std::max(bad.max_abs, b.max_abs);
            if (m.frames) {
                image::Image black = image;
                std::fill(black.pixels.begin(), black.pixels.end(), 0.0f);
                steps.add(image, black);
            }
        }
        if (m.frames) motion = steps.result();
    } catch (const std::exception &e) {
        const std::string what = e.what();
        if (!c.expect_reject) return {false, "refused: " + what};
        if (what.find(c.message) == std::string::npos)
            return {false, "refused, but the message lacks \"" + c.message + "\": " + what};
        return {true, "refused as expected: " + what};
    }
    if (c.expect_reject) return {false, "accepted, but the case expects a refusal containing \"" + c.message + "\""};
    const std::string counts = "nan " + std::to_string(bad.nan_pixels) + "  inf " + std::to_string(bad.inf_pixels) +
                               "  max|v| " + format_number(bad.max_abs) + "  bound " + format_number(c.bound);
    std::string why;
    if (bad.nan_pixels) why += std::to_string(bad.nan_pixels) + " pixels hold NaN; ";
    if (bad.inf_pixels) why += std::to_string(bad.inf_pixels) + " pixels hold Inf; ";
    if (bad.max_abs > c.bound) why += "a value exceeds the bound; ";
    std::string counted = counts;
    if (m.frames) {
        counted = std::to_string(m.frames) + " frames  " + counts + "  max jump " + format_number(motion.max_jump) +
                  " (frame " + std::to_string(motion.max_jump_frame) + ")  bound " + format_number(m.max_jump);
        // NaN jumps fail too: !(x <= bound).
        if (!(motion.max_jump <= m.max_jump))
            why += "frame " + std::to_string(motion.max_jump_frame) +
                   " jumps from the one before by more than the bound; ";
    }
    if (why.empty()) return {true, counted};
    return {false, counted + ": " + why.substr(0, why.size() - 2)};
}

} // namespace atl::metrics

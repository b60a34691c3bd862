#include "metrics/stress_run.hpp"

#include "metrics/image_metrics.hpp"
#include "metrics/table.hpp"
#include "plugin/plugin_library.hpp"

namespace atl::metrics {

HostSnapshot::HostSnapshot(const host::Host &host) : settings_(host.settings()) {
    for (const auto *p : host.plugins()) {
        Plugin s{p->id, host.enabled(p->id), {}, host.entities_json(p->id)};
        for (const auto *d : host.parameters(p->id)) s.params.emplace_back(d->name, host.parameter_json(p->id, d->name));
        plugins_.push_back(std::move(s));
    }
}

void HostSnapshot::restore(host::Host &host) const {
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

void apply(host::Host &host, const StressCase &c) {
    if (c.size) std::tie(host.settings().width, host.settings().height) = *c.size;
    if (c.camera) host.settings().camera = *c.camera;
    if (c.alone)
        for (const auto *p : host.plugins())
            if (plugin::short_name(p->id) != plugin::short_name(c.plugin)) host.set_enabled(p->id, false);
    for (const auto &[key, value] : c.set.items()) {
        const auto [owner, name] = owner_and_name(c, key);
        host.set_parameter_json(owner, name, value); // throws the host's message naming what exists
    }
    // Entities of the case's own plugin: every one of a kind the scene has, then new ones.
    for (const auto &[kind, values] : c.every.items())
        for (const auto &e : host.entity_kind(c.plugin, kind).entities())
            for (const auto &[param, value] : values.items())
                host.set_entity_parameter_json(c.plugin, kind, e.name, param, value);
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

StressOutcome run_stress_case(host::Host &host, const StressCase &c, double time, uint64_t frame) {
    NonFinite bad;
    try {
        apply(host, c);
        host.render_frame(time, frame);
        bad = count_non_finite(host.read_resource(host.output_resource()));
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
    if (why.empty()) return {true, counts};
    return {false, counts + ": " + why.substr(0, why.size() - 2)};
}

} // namespace atl::metrics

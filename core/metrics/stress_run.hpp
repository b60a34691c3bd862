// Running one stress case (stress.json, parsed by harness.hpp) on a host: `atoll stress`,
// atoll-test-host --stress and the plugins' own gtests all go through this one path.
#pragma once

#include "host/host.hpp"
#include "metrics/harness.hpp"

#include <string>
#include <vector>

namespace atl::metrics {

// What a case may change, taken before the first case and put back before each: every
// plugin's parameters, entities and enabled flag, and the render settings.
class HostSnapshot {
public:
    explicit HostSnapshot(const host::Engine &host);
    void restore(host::Engine &host) const;

private:
    struct Plugin {
        std::string id;
        bool enabled;
        std::vector<std::pair<std::string, nlohmann::ordered_json>> params;
        nlohmann::ordered_json entities;
    };
    std::vector<Plugin> plugins_;
    host::RenderSettings settings_;
};

struct StressOutcome {
    bool pass = false;
    std::string detail;
};

// Applies the case to the host as it is (size, camera, "alone", "set", "every", "add"), renders
// one frame at `time` (or, in motion, the case's frames, frame k at time + k * time_step) and
// checks the output against the case's expectation. The counts are the worst of any frame.
StressOutcome run_stress_case(host::Engine &host, const StressCase &c, double time, uint64_t frame = 0);

} // namespace atl::metrics

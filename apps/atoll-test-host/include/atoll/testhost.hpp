// Test host for plugin authors: loads ONE plugin library alone (plus any helper libraries you
// name) on a headless EGL context (Mesa llvmpipe in CI: no GPU, no display), sets its
// parameters, renders N frames of a given size and reads back any named resource. The same
// code drives the `atoll-test-host` command line, so what a gtest checks is what the CLI does.
//
// Link Atoll::testhost (find_package(Atoll)). This is a C++ library, not part of the plugin
// ABI: build your test with the same compiler family and standard library as the SDK (the
// plugin under test, loaded through the C ABI, has no such constraint). Every failure throws
// std::runtime_error whose message names the plugin, the thing and the fix.
#ifndef ATOLL_TESTHOST_HPP
#define ATOLL_TESTHOST_HPP

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#define ATOLL_TESTHOST_API __attribute__((visibility("default")))

namespace atl::testhost {

// Linear float RGBA, rows top to bottom; depth resources come back in R, G and B.
struct Image {
    uint32_t width = 0, height = 0;
    std::vector<float> pixels; // width * height * 4
    const float *at(uint32_t x, uint32_t y) const { return &pixels[(size_t(y) * width + x) * 4]; }
};

// For stress assertions: pixels holding NaN or Inf in any channel, largest finite |R|,|G|,|B|.
struct Finiteness {
    uint64_t nan_pixels = 0, inf_pixels = 0;
    double max_abs = 0;
};
ATOLL_TESTHOST_API Finiteness finiteness(const Image &image);
// PNG/JPEG get sRGB-encoded 8-bit values, EXR keeps linear floats (by extension).
ATOLL_TESTHOST_API void write_image(const std::string &path, const Image &image);

struct Options {
    uint32_t width = 64, height = 64;
    std::string output = "scene.color"; // what read() returns when no resource is named
    // Libraries loaded before the plugin, e.g. one that creates scene.color for a plugin that
    // only draws over it. Their dependencies are not searched for either.
    std::vector<std::string> helpers;
    // The shared GLSL library (#include "atoll/..."). Empty: the one installed beside the SDK.
    std::vector<std::string> shader_dirs;
    bool echo_log = true; // also print the host's log lines to stderr
    // When a loaded plugin reads scene.color or scene.depth and none creates it (a pass writing
    // it without reading it), the test host creates what is missing: scene.color cleared to opaque black
    // (0, 0, 0, 1), scene.depth cleared to the far plane (1). Its passes are "canvas.color" and
    // "canvas.depth", of plugin org.atoll.testhost.canvas. false: a missing creator fails the
    // frame, as in a scene.
    bool canvas = true;
};

struct StressResult {
    std::string name; // "<plugin short name>.<case>"
    bool pass = false;
    std::string detail;
};

// One GL context serves the whole process. Several TestHosts may live at once, but must die in
// reverse order of creation: each captures the process-wide host log while it lives.
class ATOLL_TESTHOST_API TestHost {
public:
    explicit TestHost(const std::string &plugin_file, Options options = {});
    ~TestHost();
    TestHost(const TestHost &) = delete;
    TestHost &operator=(const TestHost &) = delete;

    const std::string &id() const;                // the id the plugin declared
    std::string resource_dir() const;             // <library folder>/<id>: its shaders, stress.json
    std::vector<std::string> parameters() const;  // the plugin's parameter names, in order
    std::vector<std::string> passes() const;      // every registered pass (helpers', canvas'), from
                                                  // the graph of the last frame: render first
    std::vector<std::string> live_passes() const; // those the last frame executed, in order

    // "name=value" sets the plugin's own parameter, "kind[entity].name=value" one of its
    // entities', "plugin.name=value" (or "plugin.kind[entity].name=value") any loaded plugin's;
    // values are written as on the command line ("0.5", "1,0,0", "true", enum names).
    void set(const std::string &assignment);
    // "kind[entity]" adds an entity of the plugin's kind at its defaults, or removes it;
    // "plugin.kind[entity]" any loaded plugin's. Throws naming the kinds or entities that exist.
    void add(const std::string &entity);
    void remove(const std::string &entity);
    std::string get(const std::string &name) const; // the value as text, e.g. "0.5"
    void set_size(uint32_t width, uint32_t height);
    void set_output(const std::string &resource);
    void set_enabled(bool enabled);

    // Renders `frames` frames at time 0, dt, 2 dt... (continuing from the last call) and returns
    // the CPU milliseconds of the last one. Throws naming the pass that failed.
    double render(uint32_t frames = 1, double dt = 1.0 / 60.0);
    Image read(const std::string &resource = {}) const; // after the last frame

    // Custom panels: the titles the plugin registered, and one drawn through a recording widget
    // table (the viewer's is Dear ImGui). Each widget call becomes a line: "text <text>",
    // "slider_float <label> <value>", "checkbox <label> <0|1>", "color_edit3 <label> r,g,b",
    // "combo <label> <item>". A widget whose label is in `input` reports a user edit: it
    // receives those values (combo: the index) and returns 1, as ImGui would that frame.
    std::vector<std::string> panels() const;
    std::vector<std::string> draw_panel(size_t index = 0, const std::map<std::string, std::vector<float>> &input = {});

    // The host's log since construction, "level: message" per line.
    const std::vector<std::string> &log() const;
    bool log_contains(const std::string &text) const;

    // Runs the cases of a stress catalogue (default: <resource_dir>/stress.json, the format of
    // docs/evaluation.md): each from the same start, NaN/Inf/bound checked on the output, or
    // the refusal's message checked. `only` picks one case by name; empty runs all.
    std::vector<StressResult> run_stress(const std::string &file = {}, const std::string &only = {});

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

} // namespace atl::testhost

#endif // ATOLL_TESTHOST_HPP

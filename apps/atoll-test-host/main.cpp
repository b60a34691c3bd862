// atoll-test-host: one plugin alone on a headless context, for plugin authors and CI.
// Exit status: 0 success, 1 when a frame or a stress case fails, 2 a command-line mistake.
#include "atoll/plugin.h"
#include "atoll/testhost.hpp"

#include "command_line.hpp"

#include <cstdio>
#include <exception>
#include <string>

namespace {

struct Command {
    std::string plugin, output_file, stress, stress_file;
    std::vector<std::string> sets, adds, removes;
    uint32_t frames = 1;
    bool panels = false, no_canvas = false;
    atl::testhost::Options options;
};

int usage_error(const std::string &message) {
    std::fprintf(stderr, "atoll-test-host: %s\nRun 'atoll-test-host --help' for the options.\n", message.c_str());
    return 2;
}

int run(const Command &c) {
    atl::testhost::TestHost host(c.plugin, c.options);
    for (const auto &e : c.adds) host.add(e);
    for (const auto &e : c.removes) host.remove(e);
    for (const auto &s : c.sets) host.set(s);
    std::printf("plugin %s (%s)\n", host.id().c_str(), c.plugin.c_str());
    if (!c.stress.empty()) {
        size_t failed = 0;
        const auto results = host.run_stress(c.stress_file, c.stress == "all" ? "" : c.stress);
        for (const auto &r : results) {
            failed += !r.pass;
            std::printf("%s  %-36s %s\n", r.pass ? "PASS" : "FAIL", r.name.c_str(), r.detail.c_str());
        }
        std::printf("%zu cases: %zu passed, %zu failed\n", results.size(), results.size() - failed, failed);
        return failed ? 1 : 0;
    }
    if (c.panels) {
        const auto titles = host.panels();
        for (size_t k = 0; k < titles.size(); ++k) {
            std::printf("panel \"%s\"\n", titles[k].c_str());
            for (const auto &line : host.draw_panel(k)) std::printf("  %s\n", line.c_str());
        }
    }
    const double ms = host.render(c.frames);
    std::string live;
    for (const auto &p : host.live_passes()) live += " " + p;
    std::printf("rendered %u frame(s) at %ux%u; last frame %.3f ms CPU; live passes:%s\n", c.frames, c.options.width,
                c.options.height, ms, live.c_str());
    const auto image = host.read();
    const auto f = atl::testhost::finiteness(image);
    std::printf("%s: nan %llu  inf %llu  max|v| %g\n", c.options.output.c_str(),
                static_cast<unsigned long long>(f.nan_pixels), static_cast<unsigned long long>(f.inf_pixels),
                f.max_abs);
    if (!c.output_file.empty()) {
        atl::testhost::write_image(c.output_file, image);
        std::printf("wrote %s\n", c.output_file.c_str());
    }
    return f.nan_pixels || f.inf_pixels ? 1 : 0;
}

} // namespace

int main(int argc, char **argv) {
    Command c;
    CLI::App app("Stands one plugin library up alone on a headless OpenGL context: sets its parameters and "
                 "entities, renders frames, reads a resource back, runs its stress cases.",
                 "atoll-test-host");
    app.set_help_flag("-h,--help", "print this help and exit");
    app.set_version_flag("--version", atl::command_line::version("atoll-test-host"),
                         "print the version and the plugin ABI range, then exit");
    app.add_option("PLUGIN", c.plugin, "the plugin library (.so)")->required();
    app.add_option("--set", c.sets,
                   "NAME=VALUE of the plugin, KIND[ENTITY].NAME=VALUE of one of its entities, or "
                   "PLUGIN.NAME=VALUE of a helper; repeatable")
        ->type_name("ASSIGNMENT")
        ->allow_extra_args(false);
    app.add_option("--add", c.adds, "KIND[ENTITY]: add an entity of the plugin at its defaults; repeatable")
        ->type_name("ENTITY")
        ->allow_extra_args(false);
    app.add_option("--remove", c.removes, "KIND[ENTITY]: remove one of the plugin's entities; repeatable")
        ->type_name("ENTITY")
        ->allow_extra_args(false);
    app.add_option("--frames", c.frames, "frames to render (default 1)")->check(CLI::Range(1u, 16384u));
    atl::command_line::add_size(&app, "output size (default 64x64)", [&c](unsigned w, unsigned h) {
        c.options.width = w;
        c.options.height = h;
    });
    app.add_option("--read", c.options.output, "the resource to render and read back (default scene.color)")
        ->type_name("RESOURCE");
    app.add_option("-o", c.output_file, "write it: .png/.jpg sRGB 8-bit, .exr linear float")->type_name("FILE");
    app.add_option("--with", c.options.helpers, "load another library first (e.g. a sky); repeatable")
        ->type_name("HELPER.so")
        ->allow_extra_args(false);
    app.add_option("--shader-dir", c.options.shader_dirs,
                   "the shared GLSL library (default: the one installed beside the SDK)")
        ->type_name("DIR")
        ->allow_extra_args(false);
    app.add_flag("--no-canvas", c.no_canvas,
                 "do not create scene.color/scene.depth when no plugin does (a missing creator fails the frame)");
    app.add_option("--stress", c.stress, "run the plugin's stress cases (<plugin dir>/<id>/stress.json)")
        ->type_name("CASE|all");
    app.add_option("--stress-file", c.stress_file, "a stress catalogue elsewhere (implies --stress all)")
        ->type_name("FILE");
    app.add_flag("--panels", c.panels, "draw each custom panel once and print its widgets");
    app.footer("Without --no-canvas, scene.color starts opaque black and scene.depth at the far plane when no\n"
               "loaded plugin creates them, so a plugin that draws onto the scene is tested alone.");
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp &e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion &e) {
        return app.exit(e);
    } catch (const CLI::ParseError &e) {
        return usage_error(e.what());
    }
    c.options.canvas = !c.no_canvas;
    if (!c.stress_file.empty() && c.stress.empty()) c.stress = "all";
    try {
        return run(c);
    } catch (const std::exception &e) {
        std::fprintf(stderr, "atoll-test-host: error: %s\n", e.what());
        return 1;
    }
}

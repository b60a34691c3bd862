// atoll-test-host: one plugin alone on a headless context, for plugin authors and CI.
#include "atoll/testhost.hpp"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>

namespace {

const char *k_usage =
    "usage: atoll-test-host PLUGIN.so [options]\n"
    "  --set NAME=VALUE     a parameter of the plugin (or PLUGIN.NAME=VALUE of a helper); repeatable\n"
    "  --frames N           frames to render (default 1)\n"
    "  --size WxH           output size (default 64x64)\n"
    "  --read RESOURCE      the resource to render and read back (default scene.color)\n"
    "  -o FILE              write it: .png/.jpg sRGB 8-bit, .exr linear float\n"
    "  --with HELPER.so     load another library first (e.g. one that creates scene.color)\n"
    "  --shader-dir DIR     the shared GLSL library (default: the one installed beside the SDK)\n"
    "  --stress CASE|all    run the plugin's stress cases (<plugin dir>/<id>/stress.json)\n"
    "  --stress-file FILE   a stress catalogue elsewhere\n"
    "  --panels             draw each custom panel once and print its widgets\n"
    "Exit status: 0 on success, 1 when a frame or a stress case fails, 2 on a usage error.\n";

struct Usage : std::runtime_error {
    using std::runtime_error::runtime_error;
};

uint32_t to_u32(const std::string &text, const std::string &what) {
    size_t used = 0;
    unsigned long v = 0;
    try {
        v = std::stoul(text, &used);
    } catch (const std::exception &) {
        used = 0;
    }
    if (used != text.size() || v == 0 || v > 16384)
        throw Usage(what + " '" + text + "' is not a whole number in 1..16384");
    return static_cast<uint32_t>(v);
}

} // namespace

int main(int argc, char **argv) {
    try {
        std::string plugin, output_file, stress, stress_file;
        std::vector<std::string> sets;
        uint32_t frames = 1;
        bool panels = false;
        atl::testhost::Options options;
        for (int k = 1; k < argc; ++k) {
            const std::string a = argv[k];
            auto value = [&]() -> std::string {
                if (k + 1 >= argc) throw Usage(a + " needs a value");
                return argv[++k];
            };
            if (a == "-h" || a == "--help") {
                std::fputs(k_usage, stdout);
                return 0;
            } else if (a == "--set") sets.push_back(value());
            else if (a == "--frames") frames = to_u32(value(), "--frames");
            else if (a == "--size") {
                const std::string s = value();
                const auto x = s.find('x');
                if (x == std::string::npos) throw Usage("--size '" + s + "' is not WxH, e.g. 256x128");
                options.width = to_u32(s.substr(0, x), "--size width");
                options.height = to_u32(s.substr(x + 1), "--size height");
            } else if (a == "--read") options.output = value();
            else if (a == "-o") output_file = value();
            else if (a == "--with") options.helpers.push_back(value());
            else if (a == "--shader-dir") options.shader_dirs.push_back(value());
            else if (a == "--stress") stress = value();
            else if (a == "--stress-file") stress_file = value();
            else if (a == "--panels") panels = true;
            else if (!a.empty() && a[0] == '-') throw Usage("unknown option '" + a + "'");
            else if (plugin.empty()) plugin = a;
            else throw Usage("one plugin at a time: '" + plugin + "' and '" + a + "' given");
        }
        if (plugin.empty()) throw Usage("no plugin library given");
        if (!stress_file.empty() && stress.empty()) stress = "all";

        atl::testhost::TestHost host(plugin, options);
        for (const auto &s : sets) host.set(s);
        std::printf("plugin %s (%s)\n", host.id().c_str(), plugin.c_str());
        if (!stress.empty()) {
            size_t failed = 0;
            const auto results = host.run_stress(stress_file, stress == "all" ? "" : stress);
            for (const auto &r : results) {
                failed += !r.pass;
                std::printf("%s  %-36s %s\n", r.pass ? "PASS" : "FAIL", r.name.c_str(), r.detail.c_str());
            }
            std::printf("%zu cases: %zu passed, %zu failed\n", results.size(), results.size() - failed, failed);
            return failed ? 1 : 0;
        }
        if (panels) {
            const auto titles = host.panels();
            for (size_t k = 0; k < titles.size(); ++k) {
                std::printf("panel \"%s\"\n", titles[k].c_str());
                for (const auto &line : host.draw_panel(k)) std::printf("  %s\n", line.c_str());
            }
        }
        const double ms = host.render(frames);
        std::string live;
        for (const auto &p : host.live_passes()) live += " " + p;
        std::printf("rendered %u frame(s) at %ux%u; last frame %.3f ms CPU; live passes:%s\n", frames, options.width,
                    options.height, ms, live.c_str());
        const auto image = host.read();
        const auto f = atl::testhost::finiteness(image);
        std::printf("%s: nan %llu  inf %llu  max|v| %g\n", options.output.c_str(),
                    static_cast<unsigned long long>(f.nan_pixels), static_cast<unsigned long long>(f.inf_pixels),
                    f.max_abs);
        if (!output_file.empty()) {
            atl::testhost::write_image(output_file, image);
            std::printf("wrote %s\n", output_file.c_str());
        }
        return f.nan_pixels || f.inf_pixels ? 1 : 0;
    } catch (const Usage &e) {
        std::fprintf(stderr, "atoll-test-host: %s\n%s", e.what(), k_usage);
        return 2;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "atoll-test-host: error: %s\n", e.what());
        return 1;
    }
}

// Whole frames of a real scene with the in-tree plugins, on a headless llvmpipe context:
// scenes/lighting.json at 1280x720 as shipped, with static lights (both shadow maps cached), the
// sun moving every frame (the sun's map re-rendered each frame) and an animated caster (every map
// re-rendered). Each iteration is one frame and a glFinish, on the wall clock; ten frames after
// two that compile the programs and render the maps, and their median (`median_ms`).
#include "gl/gl_context.hpp"
#include "host/host.hpp"
#include "scene/scene_file.hpp"

#include <benchmark/benchmark.h>
#include <glad/gl.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

namespace {

std::unique_ptr<atl::gl::Context> g_context;

enum class Motion { none, sun, caster };

void lighting_scene(benchmark::State &state, Motion motion) {
    atl::host::HostOptions options;
    options.search.explicit_dirs = {ATOLL_PLUGIN_DIR};
    options.search.use_environment = false;
    options.search.use_install_dir = false;
    options.shader_dirs = {std::string(ATOLL_SOURCE_DIR) + "/shaders"};
    atl::host::Engine host(options);
    host.apply_scene(atl::scene::load_scene_file(ATOLL_SOURCE_DIR "/scenes/lighting.json"));
    if (motion == Motion::caster) {
        host.apply_assignment("lighting.directional_light[sun].direction=0.5,-0.55,0.65");
        host.apply_assignment("primitives.sphere[sphere0].bob=1");
    }
    uint64_t frame = 0;
    for (; frame < 2; ++frame) host.render_frame(double(frame) / 60.0, frame); // programs and maps
    glFinish();
    std::vector<double> ms;
    for (auto _ : state) {
        const auto start = std::chrono::steady_clock::now();
        if (motion == Motion::sun)
            host.apply_assignment("lighting.directional_light[sun].direction=" +
                                  std::to_string(0.5 + 0.01 * double(frame % 20)) + ",-0.55,0.65");
        host.render_frame(double(frame) / 60.0, frame);
        glFinish();
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
        ++frame;
    }
    std::sort(ms.begin(), ms.end());
    state.counters["median_ms"] = ms.size() % 2 ? ms[ms.size() / 2] : 0.5 * (ms[ms.size() / 2 - 1] + ms[ms.size() / 2]);
}

void BM_LightingStaticLights(benchmark::State &state) { lighting_scene(state, Motion::none); }
void BM_LightingSunMoving(benchmark::State &state) { lighting_scene(state, Motion::sun); }
void BM_LightingAnimatedCaster(benchmark::State &state) { lighting_scene(state, Motion::caster); }

BENCHMARK(BM_LightingStaticLights)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(10);
BENCHMARK(BM_LightingSunMoving)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(10);
BENCHMARK(BM_LightingAnimatedCaster)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(10);

} // namespace

int main(int argc, char **argv) {
    benchmark::Initialize(&argc, argv);
    g_context = atl::gl::create_headless_context();
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    g_context.reset();
    return 0;
}

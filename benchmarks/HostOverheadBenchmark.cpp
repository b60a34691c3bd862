// The host's own cost per frame: N passes that do nothing, with and without GPU timer queries,
// on a headless llvmpipe context at 64x64 so the GPU work is negligible.
#include "gl/gl_context.hpp"
#include "host/host.hpp"
#include "plugin/plugin_library.hpp"

#include <benchmark/benchmark.h>

namespace {

std::unique_ptr<atl::gl::Context> g_context;

void frame(benchmark::State &state, bool timer_queries, const char *dir = ATOLL_TEST_PLUGIN_DIR,
           const std::string &prefix = "org.atoll.test.empty") {
    const int passes = static_cast<int>(state.range(0));
    atl::host::HostOptions options;
    options.search.explicit_dirs = {dir};
    options.search.use_environment = false;
    options.search.use_install_dir = false;
    options.timer_queries = timer_queries;
    atl::host::Engine host(options);
    const std::string id = prefix + std::to_string(passes);
    host.load_plugins({id});
    state.SetLabel(atl::plugin::find_static(id) ? "static" : "dynamic");
    host.settings().width = 64;
    host.settings().height = 64;
    uint64_t n = 0;
    host.render_frame(0.0, n++); // compile the graph and allocate outside the timed loop
    for (auto _ : state) benchmark::DoNotOptimize(host.render_frame(0.0, n++));
    state.counters["passes"] = passes;
    state.counters["us_per_pass"] =
        benchmark::Counter(static_cast<double>(passes) * static_cast<double>(state.iterations()),
                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert, benchmark::Counter::kIs1000);
}

void BM_FrameEmptyPasses(benchmark::State &state) { frame(state, false); }
void BM_FrameEmptyPassesTimerQueries(benchmark::State &state) { frame(state, true); }
// The same chain built by atoll_add_plugin: linked into the host when ATOLL_STATIC_PLUGINS=ON,
// a module otherwise. benchmarks/static-vs-dynamic.sh runs it from both builds for the ratio.
void BM_FramePluginChain(benchmark::State &state) {
    frame(state, false, ATOLL_BENCH_PLUGIN_DIR, "org.atoll.bench.empty");
}

BENCHMARK(BM_FrameEmptyPasses)->Arg(1)->Arg(10)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FrameEmptyPassesTimerQueries)->Arg(1)->Arg(10)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FramePluginChain)->Arg(1)->Arg(10)->Arg(100)->Unit(benchmark::kMicrosecond);

} // namespace

int main(int argc, char **argv) {
    benchmark::Initialize(&argc, argv);
    g_context = atl::gl::create_headless_context();
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    g_context.reset();
    return 0;
}

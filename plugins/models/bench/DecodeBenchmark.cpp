// Load time of BoxTextured and its compressed copies (plugins/models/tests/data) through the
// plugin's loading path, images decoded by a stub (one white texel) so that only reading,
// parsing, decompressing and checking are timed: `atoll-models-benchmark`.
#include "gltf_model.hpp"

#include <benchmark/benchmark.h>

#include <fstream>
#include <iterator>
#include <string>

namespace {
std::vector<unsigned char> read_bytes(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

void load(benchmark::State &state, const char *file) {
    const std::vector<unsigned char> bytes = read_bytes(std::string(ATOLL_SOURCE_DIR) + "/" + file);
    const models::DecodeImage texel = [](const std::string &, const std::vector<unsigned char> &, uint64_t) {
        models::Texture t;
        t.width = t.height = 1;
        t.rgba = {255, 255, 255, 255};
        return t;
    };
    for (auto _ : state) benchmark::DoNotOptimize(models::load_model(file, bytes, {}, {}, texel));
    state.SetLabel(std::to_string(bytes.size()) + " bytes");
}
} // namespace

BENCHMARK_CAPTURE(load, plain, "scenes/models/BoxTextured/BoxTextured.gltf");
BENCHMARK_CAPTURE(load, quantized, "plugins/models/tests/data/BoxTextured_quantized.gltf");
BENCHMARK_CAPTURE(load, draco, "plugins/models/tests/data/BoxTextured_draco.gltf");
BENCHMARK_CAPTURE(load, meshopt, "plugins/models/tests/data/BoxTextured_meshopt.gltf");
BENCHMARK_MAIN();

// libFuzzer target: load_model on arbitrary bytes (as .gltf or .glb, by the content), then every
// animation posed, morphed and skinned. Any outcome but a model or a ModelError is a finding: a crash, a
// sanitizer report, another exception (uncaught, so it aborts), or a message with a raw byte.
#include "../gltf_model.hpp"
#include "image/image.hpp"
#include "image/image_module.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>

namespace {
void check_printable(const std::string &m) {
    for (unsigned char c : m)
        if (c < 0x20 || c > 0x7e) {
            std::fprintf(stderr, "message has the raw byte 0x%02x: %s\n", c, m.c_str());
            std::abort();
        }
}
} // namespace

// The host loads OpenImageIO as a module; here it is linked in (instrumented), behind the same seam.
const atl::image::module::Functions &atl::image::module::functions() { return *atoll_image_module(); }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
    models::Limits limits;
    limits.max_vertices = 1u << 16;
    limits.max_texture_pixels = 1u << 20;
    // External files are refused (no file system under the fuzzer); embedded images are decoded
    // by the host's reader, as the plugin has them decoded.
    auto read = [](const std::string &uri, uint64_t) -> std::vector<unsigned char> {
        throw std::runtime_error("no file '" + uri + "'");
    };
    auto decode = [](const std::string &name, const std::vector<unsigned char> &bytes, uint64_t max_pixels) {
        atl::image::ReadLimits lim;
        lim.max_pixels = max_pixels;
        const auto raw = atl::image::read_raw_memory(bytes.data(), bytes.size(), name, atl::image::all_channels, lim);
        models::Texture t;
        t.width = raw.width, t.height = raw.height;
        t.rgba.assign(size_t(t.width) * t.height * 4, 255);
        return t;
    };
    try {
        const models::Model m =
            models::load_model("fuzz.gltf", std::vector<unsigned char>(data, data + size), limits, read, decode);
        for (const auto &w : m.warnings) check_printable(w);
        std::vector<models::Vertex> posed;
        for (int a = -1; a < int(m.animations.size()) && a < 4; ++a) {
            const auto world = models::pose_nodes(m, a, 0.37);
            const auto weights = models::pose_weights(m, a, 0.37);
            models::skin_vertices(m, world, posed, &weights);
            glm::vec3 lo, hi;
            models::model_bounds(m, world, posed, lo, hi);
        }
    } catch (const models::ModelError &e) {
        check_printable(e.what());
    }
    return 0;
}

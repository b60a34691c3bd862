// libFuzzer target: parse_scene on arbitrary bytes. Any outcome but a scene or a SceneError
// is a finding: a crash, a sanitizer report, another exception (uncaught, so it aborts), or a
// message with a raw byte of the input in it.
#include "scene/scene_file.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
    try {
        atl::scene::parse_scene(std::string(reinterpret_cast<const char *>(data), size), "fuzz.json");
    } catch (const atl::scene::SceneError &e) {
        for (const char *c = e.what(); *c; ++c) {
            if (*c < 0x20 || *c > 0x7e) {
                std::fprintf(stderr, "SceneError message has the raw byte 0x%02x: %s\n", static_cast<unsigned char>(*c),
                             e.what());
                std::abort();
            }
        }
    }
    return 0;
}

// What the three programs' command lines share: the --version text, the WxH size option and the
// image limit.
#ifndef ATOLL_APPS_COMMAND_LINE_HPP
#define ATOLL_APPS_COMMAND_LINE_HPP

#include "atoll/plugin.h"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>

namespace atl::command_line {

// "<program> <version> (plugin ABI <min>..<max>)".
inline std::string version(const std::string &program) {
    return program + " " ATOLL_VERSION " (plugin ABI " + std::to_string(ATOLL_ABI_VERSION_MIN) + ".." +
           std::to_string(ATOLL_ABI_VERSION) + ")";
}

// --max-image-pixels N: the most pixels an image a scene reads may declare (HostOptions::image_limits).
inline CLI::Option *add_max_image_pixels(CLI::App *app, std::function<void(uint64_t)> set) {
    return app
        ->add_option_function<uint64_t>("--max-image-pixels", std::move(set),
                                        "the most pixels an image the scene reads may declare (default 67108864, "
                                        "8192x8192; a larger heightmap needs more)")
        ->check(CLI::Range(uint64_t(1), uint64_t(1) << 32).description(""))
        ->type_name("N");
}

// --size WIDTHxHEIGHT, each within 1..16384; a malformed value is a usage error naming it.
inline CLI::Option *add_size(CLI::App *app, const std::string &description,
                             std::function<void(unsigned, unsigned)> set) {
    return app
        ->add_option_function<std::string>(
            "--size",
            [set = std::move(set)](const std::string &s) {
                unsigned w = 0, h = 0;
                char extra = 0;
                if (std::sscanf(s.c_str(), "%ux%u%c", &w, &h, &extra) != 2 || w == 0 || h == 0 || w > 16384 ||
                    h > 16384)
                    throw CLI::ValidationError("--size", "expects WIDTHxHEIGHT within 1..16384, got '" + s + "'");
                set(w, h);
            },
            description)
        ->type_name("WxH");
}

} // namespace atl::command_line

#endif // ATOLL_APPS_COMMAND_LINE_HPP

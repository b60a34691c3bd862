// Compiling and linking GLSL from files, with #include expanded and errors mapped back to the
// file and line they came from.
#pragma once

#include "atoll/plugin.h"

#include <filesystem>
#include <string>
#include <vector>

namespace atl::gl {

struct StageSource {
    atoll_shader_stage stage;
    std::filesystem::path file;
    std::string defines;
};

class ProgramCache;

// Returns the program, or 0 with `log` holding "file:line:col: error ..." lines (and the link
// log). Shader objects are deleted before returning. With a `cache`, a program compiled before
// from the same text by the same driver is loaded from it instead (and `log` stays empty), and
// a compiled one is stored in it.
uint32_t build_program(const std::vector<StageSource> &stages, const std::vector<std::filesystem::path> &include_dirs,
                       std::string &log, ProgramCache *cache = nullptr);

// Programs built in this process and the wall time spent in them (source expansion, compile,
// link, status queries, which wait for the driver): for `ATOLL_STARTUP_TIMES` start-up reports.
struct BuildStats {
    uint32_t programs = 0;
    uint32_t stages = 0;
    uint32_t from_cache = 0; // of `programs`, loaded from a ProgramCache
    double ms = 0;
};
BuildStats build_stats();

} // namespace atl::gl

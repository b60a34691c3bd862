// GLSL source assembly: #include expansion with #line bookkeeping, and mapping of driver
// compile logs back to the file and line each error came from.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace atl::shader {

// Missing or unreadable file, missing #version, malformed directive: "FILE:LINE: message".
class ShaderSourceError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct ExpandedSource {
    std::string text;               // ready for glShaderSource
    std::vector<std::string> files; // display names; index = GLSL source-string number in #line
};

// Reads `file`, keeps its #version line first, inserts `defines` after it, and replaces each
// `#include "name"` with the named file, searched relative to the including file, then in
// `include_dirs` in order. Each file is included once per expansion (#pragma once semantics).
// Display names are relative to the first root (file's folder or include dir) that holds them.
ExpandedSource expand(const std::filesystem::path &file, const std::vector<std::filesystem::path> &include_dirs,
                      const std::string &defines = {});

// Rewrites Mesa ("3:12(5): error: x") and NVIDIA/AMD-style ("ERROR: 3:12: x", "3(12) : error")
// log lines as "file.glsl:12:5: error: x"; lines it does not recognise pass through.
std::string map_log(const std::string &log, const ExpandedSource &source);

// After a failed compile: for each SDK name (atoll_*, Atoll*) the source uses but no file it
// includes declares, the shared library's file that does, as "hint: 'AtollLight' is declared
// in atoll/lighting.glsl, which this shader does not include: add #include
// \"atoll/lighting.glsl\"" lines ("" when there is none). A type the compiler does not know is
// only a syntax error to it; this names the include instead.
std::string missing_include_hints(const ExpandedSource &source, const std::vector<std::filesystem::path> &include_dirs);

} // namespace atl::shader

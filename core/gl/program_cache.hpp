// Linked programs kept on disk as the driver's own binaries (glGetProgramBinary), so a later
// process skips compiling and linking them. Keyed by the exact text compiled (every stage's
// expanded source, defines included) and the driver's identity (vendor, renderer, GL and GLSL
// versions, binary format); a file that does not match both, is damaged, or that the driver
// refuses is a miss, and the program is compiled and stored again. Never an error: a cache
// that cannot be read or written only costs the compile.
//
// Why a cache of Atoll's own beside Mesa's shader cache: llvmpipe keys the machine code it
// caches by the program as the driver received it, and a program compiled from GLSL and one
// restored from Mesa's GLSL cache differ, so a second start on an empty Mesa cache compiled
// its variants again (1.22-1.29 s against 0.74-0.81 s warm on the island). Stored programs are
// re-created from their binary in the process that compiles them, so the first start already
// hands the driver what every later start will.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace atl::gl {

class ProgramCache {
public:
    explicit ProgramCache(std::filesystem::path dir) : dir_(std::move(dir)) {}
    bool enabled() const { return !dir_.empty(); }

    // The program stored for `key` (the compiled text), or 0. Needs a current GL context.
    uint32_t load(const std::string &key);
    // Stores the binary of the linked `program` under `key`; returns the program to use from now
    // on: one re-created from the stored binary (`program` is deleted), or `program` itself when
    // the binary cannot be had or written.
    uint32_t store(const std::string &key, uint32_t program);

private:
    std::filesystem::path file_for(const std::string &key);
    const std::string &identity();

    std::filesystem::path dir_;
    std::string identity_; // of the driver, read once
};

// $ATOLL_PROGRAM_CACHE (a folder; "off" or empty: no cache), else $XDG_CACHE_HOME/atoll/programs,
// else ~/.cache/atoll/programs; empty when none of them can be named.
std::filesystem::path default_program_cache_dir();

} // namespace atl::gl

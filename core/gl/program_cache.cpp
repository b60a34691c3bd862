#include "gl/program_cache.hpp"

#include "atoll/hash.hpp"

#include <glad/gl.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>
#include <vector>

namespace atl::gl {
namespace {

constexpr char k_magic[] = "atoll-program-binary 2\n";

uint64_t fnv1a(const std::string &text, uint64_t seed = atl::Hash::k_offset_basis) {
    return atl::Hash(seed).bytes(text.data(), text.size()).value();
}

std::string gl_string(GLenum name) {
    const auto *s = reinterpret_cast<const char *>(glGetString(name));
    return s ? s : "";
}

template <class T>
void put(std::string &out, T value) {
    out.append(reinterpret_cast<const char *>(&value), sizeof value);
}
template <class T>
bool get(const std::string &in, size_t &at, T &value) {
    if (in.size() - at < sizeof value) return false;
    std::memcpy(&value, in.data() + at, sizeof value);
    at += sizeof value;
    return true;
}
bool get_text(const std::string &in, size_t &at, std::string &text) {
    uint64_t n = 0;
    if (!get(in, at, n) || in.size() - at < n) return false;
    text.assign(in, at, n);
    at += n;
    return true;
}

} // namespace

const std::string &ProgramCache::identity() {
    if (identity_.empty()) {
        GLint format = 0, formats = 0;
        glGetIntegerv(GL_NUM_PROGRAM_BINARY_FORMATS, &formats);
        if (formats > 0) glGetIntegerv(GL_PROGRAM_BINARY_FORMATS, &format);
        identity_ = gl_string(GL_VENDOR) + " | " + gl_string(GL_RENDERER) + " | " + gl_string(GL_VERSION) + " | GLSL " +
                    gl_string(GL_SHADING_LANGUAGE_VERSION) + " | format " + std::to_string(formats > 0 ? format : -1);
    }
    return identity_;
}

std::filesystem::path ProgramCache::file_for(const std::string &key) {
    char name[32];
    std::snprintf(name, sizeof name, "%016llx.bin",
                  static_cast<unsigned long long>(fnv1a(key, fnv1a(identity() + '\0'))));
    return dir_ / name;
}

uint32_t ProgramCache::load(const std::string &key) {
    if (!enabled()) return 0;
    std::ifstream in(file_for(key), std::ios::binary);
    if (!in) return 0;
    const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // Only an exact match of the magic, the driver and the compiled text is a hit: the file name
    // is a hash, and two texts may share it.
    size_t at = sizeof k_magic - 1;
    // The binary's own checksum guards against a damaged file: not every driver checks what it
    // is handed.
    std::string stored_identity, stored_key, binary;
    uint32_t format = 0;
    uint64_t checksum = 0;
    if (data.compare(0, at, k_magic) != 0 || !get_text(data, at, stored_identity) || stored_identity != identity() ||
        !get_text(data, at, stored_key) || stored_key != key || !get(data, at, format) || !get_text(data, at, binary) ||
        !get(data, at, checksum) || at != data.size() || checksum != fnv1a(binary))
        return 0;
    const GLuint program = glCreateProgram();
    glProgramBinary(program, format, binary.data(), static_cast<GLsizei>(binary.size()));
    GLint linked = GL_FALSE;
    glGetProgramiv(program, GL_LINK_STATUS, &linked);
    if (linked) return program;
    glDeleteProgram(program); // refused (another driver build): compiled and stored again
    return 0;
}

uint32_t ProgramCache::store(const std::string &key, uint32_t program) {
    if (!enabled()) return program;
    GLint length = 0;
    glGetProgramiv(program, GL_PROGRAM_BINARY_LENGTH, &length);
    if (length <= 0) return program;
    std::string binary(static_cast<size_t>(length), '\0');
    GLenum format = 0;
    glGetProgramBinary(program, length, nullptr, &format, binary.data());

    std::string data(k_magic);
    put<uint64_t>(data, identity().size());
    data += identity();
    put<uint64_t>(data, key.size());
    data += key;
    put<uint32_t>(data, format);
    put<uint64_t>(data, binary.size());
    data += binary;
    put<uint64_t>(data, fnv1a(binary));
    // Written beside its final name and renamed over it, so a reader (another process) never
    // sees half a file.
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    const auto file = file_for(key);
    const auto temporary = file.string() + ".tmp" + std::to_string(::getpid());
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        out.write(data.data(), static_cast<std::streamsize>(data.size()));
        if (!out.flush()) {
            std::filesystem::remove(temporary, ec);
            return program;
        }
    }
    std::filesystem::rename(temporary, file, ec);
    if (ec) {
        std::filesystem::remove(temporary, ec);
        return program;
    }
    // From now on this process uses the program as a later start will load it.
    const GLuint copy = glCreateProgram();
    glProgramBinary(copy, format, binary.data(), length);
    GLint linked = GL_FALSE;
    glGetProgramiv(copy, GL_LINK_STATUS, &linked);
    if (!linked) {
        glDeleteProgram(copy);
        return program;
    }
    glDeleteProgram(program);
    return copy;
}

std::filesystem::path default_program_cache_dir() {
    if (const char *own = std::getenv("ATOLL_PROGRAM_CACHE"))
        return std::string(own) == "off" ? std::filesystem::path() : std::filesystem::path(own);
    if (const char *xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
        return std::filesystem::path(xdg) / "atoll" / "programs";
    if (const char *home = std::getenv("HOME"); home && *home)
        return std::filesystem::path(home) / ".cache" / "atoll" / "programs";
    return {};
}

} // namespace atl::gl

// The seam between the host's image functions (image_file.cpp) and the module that holds
// OpenImageIO (module/oiio_module.cpp). OpenImageIO and the ~260 libraries it needs cost a
// quarter of a second of symbol binding when a program links them, so the host links none of
// them and loads the module on first use. Both sides are built
// from one tree: C++ types cross the seam, and `version` only guards against a stale module.
#pragma once

#include "image/image.hpp"

#include <cstdint>
#include <string>

namespace atl::image::module {

inline constexpr uint32_t k_version = 2; // bump with any change below
inline constexpr const char *k_file_name = "atoll_image_oiio.so";
inline constexpr const char *k_entry = "atoll_image_module";

struct Failure {
    ImageErrorKind kind = ImageErrorKind::other;
    std::string message;
};

// Each function reports failure through `failure` and returns false instead of throwing: an
// exception thrown in a library loaded RTLD_LOCAL would have to be matched by its type's name.
struct Functions {
    uint32_t version = 0;
    // `encoded` is what goes into the file (sRGB-encoded 8-bit or linear half); `path` names
    // the target in messages, `temp` is where the file is written.
    bool (*write)(const std::string &path, const std::string &temp, const Image &encoded, bool linear,
                  Failure &failure) = nullptr;
    // `format` is the sniffed one; the file exists and is readable.
    bool (*read)(const std::string &path, const std::string &format, uint32_t channel, const ReadLimits &limits,
                 RawImage &out, Failure &failure) = nullptr;
    // The same from `size` bytes in memory (an image embedded in a model); `name` stands for the
    // file in messages.
    bool (*read_memory)(const std::string &name, const unsigned char *data, size_t size, const std::string &format,
                        uint32_t channel, const ReadLimits &limits, RawImage &out, Failure &failure) = nullptr;
};

// The module's functions, loading it on first call (thread-safe; callers wait for a load in
// progress). Throws ImageError naming the places it looked when the module is missing or stale.
const Functions &functions();

} // namespace atl::image::module

extern "C" const atl::image::module::Functions *atoll_image_module();

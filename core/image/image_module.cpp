#include "image/image_module.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <string>
#include <vector>

namespace atl::image {
namespace module {
namespace {
namespace fs = std::filesystem;

// The module lies in LIBDIR/atoll under the install prefix. The host code is either in a program
// (prefix/bin) or in a library (prefix/LIBDIR, the test host), so both are tried from the file
// this code is in.
std::vector<fs::path> candidates() {
    Dl_info info{};
    if (!dladdr(reinterpret_cast<void *>(&candidates), &info) || !info.dli_fname) return {};
    const fs::path here = fs::absolute(info.dli_fname).parent_path();
    return {(here / ".." / ATOLL_IMAGE_MODULE_RELATIVE_DIR / k_file_name).lexically_normal(),
            (here / "atoll" / k_file_name).lexically_normal()};
}

const Functions *load() {
    std::string looked;
    for (const auto &path : candidates()) {
        looked += (looked.empty() ? "" : ", ") + path.string();
        std::error_code ec;
        if (!fs::is_regular_file(path, ec)) continue;
        // RTLD_LOCAL keeps OpenImageIO's libraries out of the global scope, where every later
        // symbol lookup (the GL driver's, the plugins') would walk past all of them.
        void *handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle)
            throw ImageError("image I/O: cannot load " + path.string() + ": " + dlerror() +
                             "; check that OpenImageIO 2.4 is installed (README)");
        using Entry = const Functions *(*)();
        const auto entry = reinterpret_cast<Entry>(dlsym(handle, k_entry));
        const Functions *f = entry ? entry() : nullptr;
        if (!f || f->version != k_version || !f->read || !f->write || !f->read_memory) {
            const uint32_t version = f ? f->version : 0; // read before the module's memory goes
            dlclose(handle);
            throw ImageError("image I/O: " + path.string() + " is not this build's image module (interface version " +
                             std::to_string(version) + ", expected " + std::to_string(k_version) +
                             "); rebuild or reinstall Atoll");
        }
        return f;
    }
    throw ImageError("image I/O: the module " + std::string(k_file_name) + " is missing (looked in " + looked +
                     "); rebuild or reinstall Atoll");
}

} // namespace

const Functions &functions() {
    static const Functions *f = load(); // a failed load throws and is retried by the next call
    return *f;
}
} // namespace module

void load_library() { module::functions(); }

} // namespace atl::image

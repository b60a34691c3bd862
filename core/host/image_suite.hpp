// The host's image service (ATOLL_SUITE_IMAGES): hardened reads of files that scenes name.
#pragma once

#include "atoll/plugin.h"
#include "image/image.hpp"

#include <cstddef>
#include <cstring>
#include <filesystem>
#include <new>

namespace atl::host {

extern const atoll_images_suite_v2 k_images_suite;

// Limits every load checks against the header before reading pixels.
void set_image_limits(const image::ReadLimits &limits);
image::ReadLimits image_limits();

// Resolves a plugin-given path (see plugin.h) under its root: `scene_folder` for "scene:"
// paths (empty when no scene file was applied), else `resource_dir`; throws image::ImageError
// naming the path and the rule it breaks.
std::filesystem::path resolve_image_path(const std::string &path, const std::filesystem::path &resource_dir,
                                         const std::filesystem::path &scene_folder, const char *what = "image");

// The host's file service (ATOLL_SUITE_FILES): whole files under the same path rules.
extern const atoll_files_suite_v1 k_files_suite;

// The structs the host lends a plugin (atoll_image, atoll_file) share one protocol: they
// begin with struct_size and own a host-side `Lent` through host_private until released.
// lend() zeroes `out` (keeping struct_size) and attaches a new Lent; nullptr when `out` is too
// small to hold host_private or memory ran out (lent_status() says which).
template <class Desc>
bool holds_host_private(const Desc *d) {
    return d && d->struct_size >= offsetof(Desc, host_private) + sizeof(void *);
}
template <class Desc>
void clear_keeping_size(Desc *d) {
    const uint32_t size = d->struct_size;
    std::memset(d, 0, size);
    d->struct_size = size;
}
template <class Lent, class Desc>
Lent *lend(Desc *out) {
    if (!holds_host_private(out)) return nullptr;
    clear_keeping_size(out);
    Lent *lent = new (std::nothrow) Lent;
    out->host_private = lent;
    return lent;
}
template <class Desc>
atoll_status lent_status(const Desc *out) {
    return holds_host_private(out) ? ATOLL_ERROR : ATOLL_ERROR_INVALID; // no room for even the error
}
template <class Lent, class Desc>
void release_lent(Desc *d) {
    if (!holds_host_private(d)) return;
    delete static_cast<Lent *>(d->host_private);
    clear_keeping_size(d);
}

// Defined in suites.cpp: the plugin record is private there. The scene folder is that of the
// plugin's own host, so hosts in one process resolve "scene:" paths each against its scene.
const char *plugin_resource_dir(atoll_host *host);
const std::filesystem::path &plugin_scene_folder(atoll_host *host);

} // namespace atl::host

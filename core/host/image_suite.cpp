#include "host/image_suite.hpp"

#include "util/printable.hpp"

#include <algorithm>
#include <limits>
#include <mutex>
#include <string>

namespace atl::host {
namespace {
namespace fs = std::filesystem;

std::mutex g_mutex;
image::ReadLimits g_limits;

// What the host keeps behind atoll_image::host_private.
struct Lent {
    image::RawImage image;
    std::string error;
};

bool escapes(const fs::path &p) {
    for (const auto &part : p)
        if (part == "..") return true;
    return false;
}

// Runs `read` (which fills a RawImage) into `out`, turning every failure into a status and a
// message that the plugin may print.
template <class Read>
atoll_status lend_image(atoll_image *out, const std::string &name, Read &&read) {
    Lent *lent = lend<Lent>(out);
    if (!lent) return lent_status(out);
    try {
        lent->image = read();
    } catch (const image::ImageError &e) {
        // The name came from a scene or a plugin, and may hold any bytes.
        lent->error = util::printable(e.what());
        out->error = lent->error.c_str();
        const auto k = e.kind();
        return k == image::ImageErrorKind::not_found                                          ? ATOLL_ERROR_NOT_FOUND
               : k == image::ImageErrorKind::bad_channel || k == image::ImageErrorKind::other ? ATOLL_ERROR_INVALID
                                                                                              : ATOLL_ERROR;
    } catch (const std::exception &e) { // bad_alloc of the pixel vector, filesystem errors
        lent->error = util::printable("image '" + name + "' failed to load: " + e.what());
        out->error = lent->error.c_str();
        return ATOLL_ERROR;
    }
    const auto &im = lent->image;
    out->width = im.width;
    out->height = im.height;
    out->channels = im.channels;
    out->pixels = im.pixels.data();
    out->file_channels = im.file_channels;
    out->bits_per_channel = im.bits;
    out->is_float = im.is_float ? 1u : 0u;
    out->format = im.format.c_str();
    return ATOLL_OK;
}

atoll_status load(atoll_host *host, const char *path, uint32_t channel, atoll_image *out) {
    const std::string name = path ? path : "";
    return lend_image(out, name, [&] {
        const fs::path file = resolve_image_path(name, plugin_resource_dir(host), plugin_scene_folder(host));
        return image::read_raw(file.string(), channel, image_limits());
    });
}

atoll_status load_memory(atoll_host *, const void *data, uint64_t size, const char *name_in, uint32_t channel,
                         uint64_t max_pixels, atoll_image *out) {
    const std::string name = name_in && *name_in ? name_in : "image in memory";
    return lend_image(out, name, [&] {
        if (!data || size == 0 || size > std::numeric_limits<size_t>::max())
            throw image::ImageError(name + ": no image bytes were given", image::ImageErrorKind::other);
        image::ReadLimits limits = image_limits();
        if (max_pixels != 0) limits.max_pixels = std::min(limits.max_pixels, max_pixels);
        return image::read_raw_memory(data, size_t(size), name, channel, limits);
    });
}

void release(atoll_host *, atoll_image *img) { release_lent<Lent>(img); }
} // namespace

// One table serves v1 and v2 requests: v2 only appends to v1.
const atoll_images_suite_v2 k_images_suite = {sizeof(atoll_images_suite_v2), load, release, load_memory};

void set_image_limits(const image::ReadLimits &limits) {
    std::lock_guard lock(g_mutex);
    g_limits = limits;
}

image::ReadLimits image_limits() {
    std::lock_guard lock(g_mutex);
    return g_limits;
}

fs::path resolve_image_path(const std::string &path, const fs::path &resource_dir, const fs::path &scene_folder,
                            const char *what) {
    using image::ImageError;
    using K = image::ImageErrorKind;
    std::string rel = path;
    fs::path root = resource_dir;
    const bool in_scene = rel.rfind("scene:", 0) == 0;
    if (in_scene) {
        rel = rel.substr(6);
        root = scene_folder;
        if (root.empty())
            throw ImageError(std::string(what) + " path '" + path +
                                 "': no scene file was applied, so 'scene:' paths have "
                                 "no folder; load the scene from a file or use a path in the plugin's folder",
                             K::other);
    }
    const fs::path p(rel);
    if (rel.empty() || p.is_absolute() || rel.find('\\') != std::string::npos || escapes(p))
        throw ImageError(std::string(what) + " path '" + path +
                             "' is refused: paths must be relative, without '..' or '\\', "
                             "and stay inside the " +
                             std::string(in_scene ? "scene's folder" : "plugin's folder") + " (" + root.string() +
                             "); copy the file there and name it relative to it",
                         K::other);
    // A symbolic link could still point outside the root: compare the resolved paths too.
    std::error_code ec;
    const fs::path base = fs::weakly_canonical(root, ec);
    const fs::path full = fs::weakly_canonical(root / p, ec);
    const auto [b, f] = std::mismatch(base.begin(), base.end(), full.begin(), full.end());
    if (ec || b != base.end())
        throw ImageError(std::string(what) + " path '" + path + "' resolves to " + full.string() + ", outside " +
                             base.string() + " (through a symbolic link); refusing to read it",
                         K::other);
    return full;
}

} // namespace atl::host

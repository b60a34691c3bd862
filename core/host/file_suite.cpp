// The host's file service (ATOLL_SUITE_FILES): whole files that scenes name, read under the
// image service's path rules, refused from their size before a byte is read.
#include "host/image_suite.hpp"

#include "util/printable.hpp"

#include <fstream>
#include <string>
#include <vector>

namespace atl::host {
namespace {
namespace fs = std::filesystem;

struct Lent {
    std::vector<unsigned char> bytes;
    std::string error;
};

atoll_status read(atoll_host *host, const char *path, uint64_t max_bytes, atoll_file *out) {
    Lent *lent = lend<Lent>(out);
    if (!lent) return lent_status(out);
    const std::string name = path ? path : "";
    auto fail = [&](const std::string &why, atoll_status s) {
        lent->error = util::printable(why);
        out->error = lent->error.c_str();
        return s;
    };
    try {
        const fs::path file = resolve_image_path(name, plugin_resource_dir(host), plugin_scene_folder(host), "file");
        std::error_code ec;
        if (!fs::is_regular_file(file, ec))
            return fail("file '" + name + "' (" + file.string() + ") does not exist or is not a regular file",
                        ATOLL_ERROR_NOT_FOUND);
        const uintmax_t bytes = fs::file_size(file, ec);
        if (ec) return fail("file '" + name + "': cannot read its size: " + ec.message(), ATOLL_ERROR);
        if (bytes > max_bytes)
            return fail("file '" + name + "' has " + std::to_string(bytes) + " bytes, over the limit of " +
                            std::to_string(max_bytes) + "; raise the limit or use a smaller file",
                        ATOLL_ERROR_INVALID);
        std::ifstream in(file, std::ios::binary);
        lent->bytes.resize(size_t(bytes));
        if (!in || !in.read(reinterpret_cast<char *>(lent->bytes.data()), std::streamsize(bytes)))
            return fail("file '" + name + "' (" + file.string() + ") cannot be read", ATOLL_ERROR);
    } catch (const image::ImageError &e) {
        return fail(e.what(), ATOLL_ERROR_INVALID);
    } catch (const std::exception &e) {
        return fail("file '" + name + "' failed to read: " + e.what(), ATOLL_ERROR);
    }
    out->data = lent->bytes.data();
    out->size = lent->bytes.size();
    return ATOLL_OK;
}

void release(atoll_host *, atoll_file *f) { release_lent<Lent>(f); }
} // namespace

const atoll_files_suite_v1 k_files_suite = {sizeof(atoll_files_suite_v1), read, release};

} // namespace atl::host

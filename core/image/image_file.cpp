#include "image/image.hpp"
#include "image/image_module.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <unistd.h>

namespace atl::image {
namespace {
namespace fs = std::filesystem;

std::string lower_extension(const std::string &path) {
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext;
}

bool is_float_format(const std::string &ext) { return ext == ".exr" || ext == ".hdr"; }
} // namespace

float linear_to_srgb(float c) {
    if (!(c > 0.0f)) return 0.0f; // also maps NaN to 0
    if (c >= 1.0f) return 1.0f;
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

float srgb_to_linear(float s) {
    if (!(s > 0.0f)) return 0.0f;
    if (s >= 1.0f) return 1.0f;
    return s <= 0.04045f ? s / 12.92f : std::pow((s + 0.055f) / 1.055f, 2.4f);
}

Image encode_srgb(const Image &linear) {
    Image out = linear;
    for (size_t k = 0; k < out.pixels.size(); ++k) {
        float &v = out.pixels[k];
        v = (k % 4 == 3 || linear.display_encoded) ? std::clamp(std::isfinite(v) ? v : 0.0f, 0.0f, 1.0f)
                                                   : linear_to_srgb(v);
    }
    out.display_encoded = true;
    return out;
}

namespace {
Image decode_srgb(const Image &encoded) {
    Image out = encoded;
    for (size_t k = 0; k < out.pixels.size(); ++k)
        if (k % 4 != 3) out.pixels[k] = srgb_to_linear(out.pixels[k]);
    out.display_encoded = false;
    return out;
}
} // namespace

void write_image(const std::string &path, const Image &image) {
    if (image.width == 0 || image.height == 0 ||
        image.pixels.size() != static_cast<size_t>(image.width) * image.height * 4)
        throw ImageError(path + ": refusing to write an empty or malformed image");
    const std::string ext = lower_extension(path);
    const fs::path target = fs::absolute(path);
    static std::atomic<unsigned> counter{0};
    // The temporary keeps the extension so OpenImageIO picks the same writer.
    const fs::path temp = target.parent_path() / ("." + target.stem().string() + ".tmp-" + std::to_string(getpid()) +
                                                  "-" + std::to_string(counter++) + ext);
    const auto &io = module::functions();
    const bool linear = is_float_format(ext);
    const Image encoded = linear ? (image.display_encoded ? decode_srgb(image) : image) : encode_srgb(image);
    module::Failure failure;
    if (!io.write(path, temp.string(), encoded, linear, failure)) {
        std::error_code ec;
        fs::remove(temp, ec);
        throw ImageError(failure.message, failure.kind);
    }
    std::error_code ec;
    fs::rename(temp, target, ec);
    if (ec) {
        fs::remove(temp, ec);
        throw ImageError(path + ": cannot move the finished image into place: " + ec.message());
    }
}

const char *kind_name(ImageErrorKind kind) {
    switch (kind) {
    case ImageErrorKind::not_found: return "not_found";
    case ImageErrorKind::unreadable: return "unreadable";
    case ImageErrorKind::unknown_format: return "unknown_format";
    case ImageErrorKind::corrupt_header: return "corrupt_header";
    case ImageErrorKind::too_large: return "too_large";
    case ImageErrorKind::corrupt_pixels: return "corrupt_pixels";
    case ImageErrorKind::out_of_memory: return "out_of_memory";
    case ImageErrorKind::bad_channel: return "bad_channel";
    default: return "other";
    }
}

std::string sniff_format(const unsigned char *b, size_t n) {
    auto is = [&](std::initializer_list<int> sig) {
        if (n < sig.size()) return false;
        size_t k = 0;
        for (int v : sig)
            if (b[k++] != v) return false;
        return true;
    };
    if (is({0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a})) return "png";
    if (is({0x76, 0x2f, 0x31, 0x01})) return "openexr";
    if (is({'I', 'I', 42, 0}) || is({'M', 'M', 0, 42}) || is({'I', 'I', 43, 0}) || is({'M', 'M', 0, 43})) return "tiff";
    if (is({0xff, 0xd8, 0xff})) return "jpeg";
    if (is({'#', '?'})) return "hdr";
    if (is({'B', 'M'})) return "bmp";
    return "";
}

std::string sniff_format(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    unsigned char b[16] = {};
    in.read(reinterpret_cast<char *>(b), sizeof b);
    return sniff_format(b, size_t(std::max<std::streamsize>(in.gcount(), 0)));
}

namespace {
ImageError unknown_format(const std::string &name) {
    return ImageError(name + ": the content is no image format Atoll reads (unknown_format); "
                             "expected PNG, OpenEXR, TIFF, JPEG, HDR or BMP",
                      ImageErrorKind::unknown_format);
}
} // namespace

RawImage read_raw(const std::string &path, uint32_t channel, const ReadLimits &limits) {
    using K = ImageErrorKind;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
        throw ImageError(path + ": no such image file (not_found); check the path and that it names a file",
                         K::not_found);
    if (!std::ifstream(path, std::ios::binary))
        throw ImageError(path + ": cannot open the file for reading (unreadable); check its permissions",
                         K::unreadable);
    // The extension is a claim the file makes about itself; the content decides the reader.
    const std::string format = sniff_format(path);
    if (format.empty()) throw unknown_format(path);
    RawImage out;
    module::Failure failure;
    if (!module::functions().read(path, format, channel, limits, out, failure))
        throw ImageError(failure.message, failure.kind);
    return out;
}

RawImage read_raw_memory(const void *data, size_t size, const std::string &name, uint32_t channel,
                         const ReadLimits &limits) {
    const auto *bytes = static_cast<const unsigned char *>(data);
    if (!bytes || size == 0)
        throw ImageError(name + ": the image has no bytes (corrupt_header)", ImageErrorKind::corrupt_header);
    const std::string format = sniff_format(bytes, size);
    if (format.empty()) throw unknown_format(name);
    RawImage out;
    module::Failure failure;
    if (!module::functions().read_memory(name, bytes, size, format, channel, limits, out, failure))
        throw ImageError(failure.message, failure.kind);
    return out;
}

Image read_image(const std::string &path) {
    const RawImage raw = read_raw(path);
    Image image;
    image.width = raw.width;
    image.height = raw.height;
    image.pixels.resize(static_cast<size_t>(image.width) * image.height * 4);
    const uint32_t channels = raw.channels;
    for (size_t p = 0; p < static_cast<size_t>(image.width) * image.height; ++p) {
        const float *s = &raw.pixels[p * channels];
        float *d = &image.pixels[p * 4];
        if (channels >= 3) {
            d[0] = s[0], d[1] = s[1], d[2] = s[2];
        } else {
            d[0] = d[1] = d[2] = s[0];
        }
        d[3] = channels >= 4 ? s[3] : channels == 2 ? s[1] : 1.0f;
    }
    return image;
}

namespace {
Difference compare_channels(const Image &a, const Image &b, bool with_alpha) {
    if (a.width != b.width || a.height != b.height)
        throw ImageError("image sizes differ: " + std::to_string(a.width) + "x" + std::to_string(a.height) + " and " +
                         std::to_string(b.width) + "x" + std::to_string(b.height));
    Difference d;
    double sum = 0;
    size_t counted = 0;
    for (size_t k = 0; k < a.pixels.size(); ++k) {
        if (!with_alpha && k % 4 == 3) continue;
        const float delta = std::abs(a.pixels[k] - b.pixels[k]);
        const float v = std::isnan(delta) ? INFINITY : delta;
        d.max = std::max(d.max, v);
        sum += v;
        ++counted;
    }
    d.mean = counted ? sum / static_cast<double>(counted) : 0.0;
    return d;
}
} // namespace

Difference compare(const Image &a, const Image &b) { return compare_channels(a, b, true); }
Difference compare_rgb(const Image &a, const Image &b) { return compare_channels(a, b, false); }

Image difference_image(const Image &a, const Image &b, float gain) {
    Image d = a;
    for (size_t k = 0; k < d.pixels.size(); ++k)
        d.pixels[k] = k % 4 == 3 ? 1.0f : std::min(1.0f, gain * std::abs(a.pixels[k] - b.pixels[k]));
    return d;
}

} // namespace atl::image

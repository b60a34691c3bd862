#include "image/image.hpp"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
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

Image encode_srgb(const Image &linear) {
    Image out = linear;
    for (size_t k = 0; k < out.pixels.size(); ++k) {
        float &v = out.pixels[k];
        v = (k % 4 == 3) ? std::clamp(std::isfinite(v) ? v : 0.0f, 0.0f, 1.0f) : linear_to_srgb(v);
    }
    return out;
}

void write_image(const std::string &path, const Image &image) {
    if (image.width == 0 || image.height == 0 ||
        image.pixels.size() != static_cast<size_t>(image.width) * image.height * 4)
        throw ImageError(path + ": refusing to write an empty or malformed image");
    const std::string ext = lower_extension(path);
    const fs::path target = fs::absolute(path);
    static std::atomic<unsigned> counter{0};
    // The temporary keeps the extension so OpenImageIO picks the same writer.
    const fs::path temp = target.parent_path() /
                          ("." + target.stem().string() + ".tmp-" + std::to_string(getpid()) + "-" +
                           std::to_string(counter++) + ext);
    auto out = OIIO::ImageOutput::create(temp.string());
    if (!out)
        throw ImageError(path + ": cannot write this format (" + OIIO::geterror() +
                         "); use .png or .exr");
    const bool linear = is_float_format(ext);
    OIIO::ImageSpec spec(static_cast<int>(image.width), static_cast<int>(image.height), 4,
                         linear ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", linear ? "Linear" : "sRGB");
    const Image encoded = linear ? image : encode_srgb(image);
    bool ok = out->open(temp.string(), spec) &&
              out->write_image(OIIO::TypeDesc::FLOAT, encoded.pixels.data());
    ok = out->close() && ok;
    if (!ok) {
        const std::string why = out->geterror();
        std::error_code ec;
        fs::remove(temp, ec);
        throw ImageError(path + ": writing failed: " + why);
    }
    std::error_code ec;
    fs::rename(temp, target, ec);
    if (ec) {
        fs::remove(temp, ec);
        throw ImageError(path + ": cannot move the finished image into place: " + ec.message());
    }
}

Image read_image(const std::string &path) {
    try {
        auto in = OIIO::ImageInput::open(path);
        if (!in) throw ImageError(path + ": cannot read image: " + OIIO::geterror());
        const OIIO::ImageSpec &spec = in->spec();
        if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 ||
            static_cast<int64_t>(spec.width) * spec.height > (int64_t(1) << 28))
            throw ImageError(path + ": image size " + std::to_string(spec.width) + "x" +
                             std::to_string(spec.height) + " is empty or too large");
        const int channels = spec.nchannels;
        std::vector<float> raw(static_cast<size_t>(spec.width) * spec.height * channels);
        if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, raw.data()))
            throw ImageError(path + ": cannot read pixels: " + in->geterror());
        Image image;
        image.width = static_cast<uint32_t>(spec.width);
        image.height = static_cast<uint32_t>(spec.height);
        image.pixels.resize(static_cast<size_t>(image.width) * image.height * 4);
        for (size_t p = 0; p < static_cast<size_t>(image.width) * image.height; ++p) {
            const float *s = &raw[p * channels];
            float *d = &image.pixels[p * 4];
            if (channels >= 3) {
                d[0] = s[0], d[1] = s[1], d[2] = s[2];
            } else {
                d[0] = d[1] = d[2] = s[0];
            }
            d[3] = channels == 4 ? s[3] : channels == 2 ? s[1] : 1.0f;
        }
        return image;
    } catch (const ImageError &) {
        throw;
    } catch (const std::exception &e) {
        throw ImageError(path + ": cannot read image: " + e.what());
    }
}

Difference compare(const Image &a, const Image &b) {
    if (a.width != b.width || a.height != b.height)
        throw ImageError("image sizes differ: " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                         " and " + std::to_string(b.width) + "x" + std::to_string(b.height));
    Difference d;
    double sum = 0;
    for (size_t k = 0; k < a.pixels.size(); ++k) {
        const float delta = std::abs(a.pixels[k] - b.pixels[k]);
        const float v = std::isnan(delta) ? INFINITY : delta;
        d.max = std::max(d.max, v);
        sum += v;
    }
    d.mean = a.pixels.empty() ? 0.0 : sum / static_cast<double>(a.pixels.size());
    return d;
}

} // namespace atl::image

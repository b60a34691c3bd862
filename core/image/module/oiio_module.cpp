// The host's image reading and writing through OpenImageIO, in a module of its own so that only
// a program that touches an image file pays for loading OpenImageIO (image_module.hpp).
#include "image/image_module.hpp"
#include "util/printable.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <new>

namespace {
using atl::image::ImageError;
using atl::image::RawImage;
using atl::image::ReadLimits;
using K = atl::image::ImageErrorKind;
namespace module = atl::image::module;
using atl::util::printable;

bool write(const std::string &path, const std::string &temp, const atl::image::Image &encoded, bool linear,
           module::Failure &failure) {
    try {
        auto out = OIIO::ImageOutput::create(temp);
        if (!out) {
            failure = {K::other,
                       path + ": cannot write this format (" + printable(OIIO::geterror()) + "); use .png or .exr"};
            return false;
        }
        OIIO::ImageSpec spec(static_cast<int>(encoded.width), static_cast<int>(encoded.height), 4,
                             linear ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::UINT8);
        spec.attribute("oiio:ColorSpace", linear ? "Linear" : "sRGB");
        // Colour and alpha are written as they are: OpenImageIO would otherwise divide PNG colour
        // by alpha (its "associated alpha" convention), turning RGB 0.7 at alpha 0.5 into white.
        spec.attribute("oiio:UnassociatedAlpha", 1);
        if (out->format_name() == std::string("png")) {
            // zlib's fastest level: the default (6) spent several times longer compressing a
            // 1280x720 frame than the rest of writing it, for files about a fifth smaller.
            spec.attribute("png:compressionLevel", 1);
            // One filter (Sub) for every row instead of libpng's per-row trial of all five: faster
            // to write, and on rendered frames no larger.
            spec.attribute("png:filter", 0x10);
        }
        bool ok = out->open(temp, spec) && out->write_image(OIIO::TypeDesc::FLOAT, encoded.pixels.data());
        ok = out->close() && ok;
        if (!ok) {
            failure = {K::other, path + ": writing failed: " + printable(out->geterror())};
            return false;
        }
        return true;
    } catch (const std::exception &e) {
        OIIO::geterror();
        failure = {K::other, path + ": writing failed: " + printable(e.what())};
        return false;
    }
}

// `what` opens every message about a damaged file ("PATH: damaged FORMAT file").
// `proxy`: the bytes to read instead of the file `path` (then only a name in messages).
RawImage decode(const std::string &path, const std::string &what, const std::string &format, uint32_t channel,
                const ReadLimits &limits, K &stage, OIIO::Filesystem::IOProxy *proxy) {
    auto in = OIIO::ImageInput::create(format);
    if (!in)
        throw ImageError(path + ": no " + format + " reader in OpenImageIO: " + printable(OIIO::geterror()),
                         K::unknown_format);
    OIIO::ImageSpec spec, config;
    config.attribute("oiio:UnassociatedAlpha", 1); // colour as stored, not multiplied by alpha
    if (proxy) {
        if (!in->supports("ioproxy"))
            throw ImageError(path + ": OpenImageIO's " + format +
                                 " reader cannot read from memory (unknown_format); "
                                 "use a PNG or JPEG image",
                             K::unknown_format);
        config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
    }
    if (!in->open(path, spec, config))
        throw ImageError(what + " (corrupt_header): " + printable(in->geterror()), K::corrupt_header);
    const uint64_t pixels = uint64_t(std::max(spec.width, 0)) * uint64_t(std::max(spec.height, 0));
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.depth > 1)
        throw ImageError(what + " (corrupt_header): declares an empty or 3D image of " + std::to_string(spec.width) +
                             "x" + std::to_string(spec.height) + "x" + std::to_string(spec.nchannels) + " channels",
                         K::corrupt_header);
    if (channel != atl::image::all_channels && channel >= uint32_t(spec.nchannels))
        throw ImageError(path + ": has " + std::to_string(spec.nchannels) + " channel(s), no channel " +
                             std::to_string(channel) + " (bad_channel); pick a channel below " +
                             std::to_string(spec.nchannels),
                         K::bad_channel);
    const uint32_t chans = channel == atl::image::all_channels ? uint32_t(spec.nchannels) : 1u;
    const uint64_t bytes = pixels * chans * sizeof(float);
    // Before any pixel is read: a header is cheap to forge, the allocation it asks for is not.
    if (pixels > limits.max_pixels || bytes > limits.max_bytes)
        throw ImageError(path + ": declares " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                             " pixels (" + std::to_string(bytes >> 20) + " MiB as float), over the limit of " +
                             std::to_string(limits.max_pixels) + " pixels and " +
                             std::to_string(limits.max_bytes >> 20) +
                             " MiB (too_large); use a smaller image, or raise the limit (atoll --max-image-pixels)",
                         K::too_large);
    stage = K::corrupt_pixels;
    RawImage out;
    out.width = uint32_t(spec.width);
    out.height = uint32_t(spec.height);
    out.channels = chans;
    out.file_channels = uint32_t(spec.nchannels);
    out.bits = uint32_t(spec.format.size() * 8);
    out.is_float = spec.format.is_floating_point();
    out.format = format;
    out.pixels.resize(pixels * chans);
    const int first = channel == atl::image::all_channels ? 0 : int(channel);
    if (!in->read_image(0, 0, first, first + int(chans), OIIO::TypeDesc::FLOAT, out.pixels.data()))
        throw ImageError(what + " (corrupt_pixels): " + printable(in->geterror()), K::corrupt_pixels);
    in->close();
    return out;
}

bool read_from(const std::string &path, const std::string &format, uint32_t channel, const ReadLimits &limits,
               RawImage &out, module::Failure &failure, OIIO::Filesystem::IOProxy *proxy) {
    const std::string what = path + ": damaged " + format + (proxy ? " image" : " file");
    K stage = K::corrupt_header; // where a decoder's own exception came from
    auto stage_name = [&] { return stage == K::corrupt_header ? " (corrupt_header): " : " (corrupt_pixels): "; };
    try {
        out = decode(path, what, format, channel, limits, stage, proxy);
        return true;
    } catch (const ImageError &e) {
        failure = {e.kind(), e.what()};
    } catch (const std::bad_alloc &) {
        failure = {K::out_of_memory, what + " (out_of_memory): the decoder ran out of memory; the file probably "
                                            "declares a huge size"};
    } catch (const std::exception &e) {
        failure = {stage, what + stage_name() + printable(e.what())};
    } catch (...) {
        failure = {stage, what + stage_name() + "the decoder threw a non-standard exception"};
    }
    OIIO::geterror(); // drop OpenImageIO's pending global message so it does not leak into the next one
    return false;
}

bool read(const std::string &path, const std::string &format, uint32_t channel, const ReadLimits &limits, RawImage &out,
          module::Failure &failure) {
    return read_from(path, format, channel, limits, out, failure, nullptr);
}

bool read_memory(const std::string &name, const unsigned char *data, size_t size, const std::string &format,
                 uint32_t channel, const ReadLimits &limits, RawImage &out, module::Failure &failure) {
    OIIO::Filesystem::IOMemReader proxy(data, size);
    return read_from(name, format, channel, limits, out, failure, &proxy);
}

const module::Functions k_functions{module::k_version, write, read, read_memory};
} // namespace

extern "C" __attribute__((visibility("default"))) const module::Functions *atoll_image_module() { return &k_functions; }

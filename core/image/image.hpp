// Images as the host handles them: RGBA, 32-bit float, rows top to bottom; read and written
// only through OpenImageIO.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace atl::image {

// What went wrong, so callers and tests can tell a hostile file from a missing one.
enum class ImageErrorKind {
    other,          // writing, comparing, size mismatches
    not_found,      // no such file, or not a regular file
    unreadable,     // the file exists but cannot be read (permissions, I/O)
    unknown_format, // the content matches no format the reader knows
    corrupt_header, // the format is known but its header is damaged
    too_large,      // the header declares more pixels or bytes than the limits allow
    corrupt_pixels, // the header is fine but the pixel data is damaged or truncated
    out_of_memory,  // the decoder ran out of memory (std::bad_alloc)
    bad_channel     // the requested channel does not exist
};
const char *kind_name(ImageErrorKind kind); // "corrupt_header", ...

class ImageError : public std::runtime_error {
public:
    explicit ImageError(const std::string &what, ImageErrorKind kind = ImageErrorKind::other)
        : std::runtime_error(what), kind_(kind) {}
    ImageErrorKind kind() const noexcept { return kind_; }

private:
    ImageErrorKind kind_;
};

struct Image {
    uint32_t width = 0, height = 0;
    std::vector<float> pixels; // width * height * 4
    // The values are already sRGB-encoded for an 8-bit display (the host's display.color, a
    // tone mapper's output), so writers and encode_srgb must not encode them a second time.
    bool display_encoded = false;
    float *at(uint32_t x, uint32_t y) { return &pixels[(static_cast<size_t>(y) * width + x) * 4]; }
    const float *at(uint32_t x, uint32_t y) const { return &pixels[(static_cast<size_t>(y) * width + x) * 4]; }
};

// Writes atomically: a temporary file in the same folder, then rename, so a reader never sees
// half an image and a failed write leaves an older file intact. PNG, JPEG and TIFF (8-bit)
// get sRGB-encoded values clamped to [0, 1]; EXR and HDR keep linear floats (EXR as half). A
// display_encoded image goes into an 8-bit file as it is, and is decoded to linear for EXR/HDR.
void write_image(const std::string &path, const Image &image);

// Loads OpenImageIO now instead of at the first image read or write (image_module.hpp), for a
// program sure to touch images: before the GL driver is loaded its libraries bind faster, since
// every symbol lookup walks the libraries already loaded (and the driver's own load then does not
// walk OpenImageIO's 260). Throws ImageError as a read would.
void load_library();

// Reads any format OpenImageIO knows, expanding grey and RGB to RGBA (alpha 1). Values are as
// stored (PNG stays sRGB-encoded, in [0, 1]).
Image read_image(const std::string &path);

// Hardened reading for files nobody vouches for (heightmaps named by scene files): the format
// is detected from the content, not the extension; the header is read first and a declared
// size above the limits is refused before any pixel is read; every exception the decoder can
// throw (std::bad_alloc included) becomes an ImageError naming the file and the kind.
struct ReadLimits {
    uint64_t max_pixels = uint64_t(1) << 26; // 64 Mi pixels: 8192x8192
    uint64_t max_bytes = uint64_t(1) << 30;  // of the float buffer handed back
    // Up to `pixels` pixels, with room for the float RGBA copy handed back of an image that big.
    static ReadLimits for_pixels(uint64_t pixels) {
        ReadLimits l;
        l.max_pixels = pixels;
        if (pixels * 4 * sizeof(float) > l.max_bytes) l.max_bytes = pixels * 4 * sizeof(float);
        return l;
    }
};
constexpr uint32_t all_channels = 0xffffffffu;

struct RawImage {
    uint32_t width = 0, height = 0, channels = 0; // channels handed back
    uint32_t file_channels = 0;
    uint32_t bits = 0;         // per channel as stored: 8, 16, 32...
    bool is_float = false;     // stored as half/float (heights in metres), not normalised integers
    std::string format;        // OpenImageIO's name: "png", "openexr", "tiff"...
    std::vector<float> pixels; // width * height * channels, rows top to bottom; integers in [0, 1]
};
// `channel` picks one channel, or all_channels for every one.
RawImage read_raw(const std::string &path, uint32_t channel = all_channels, const ReadLimits &limits = {});
// The same for `size` bytes in memory (an image embedded in a model), under the same limits;
// `name` stands for the file in every message.
RawImage read_raw_memory(const void *data, size_t size, const std::string &name, uint32_t channel = all_channels,
                         const ReadLimits &limits = {});
// The format a file's first bytes announce ("png", "openexr", "tiff", "jpeg", ...), "" if none.
std::string sniff_format(const std::string &path);
std::string sniff_format(const unsigned char *bytes, size_t size);

// Magnum's CompareImage: the largest and the mean absolute per-channel difference.
struct Difference {
    float max = 0;
    double mean = 0;
};
Difference compare(const Image &a, const Image &b); // throws ImageError on a size mismatch
// RGB only: alpha (1 everywhere in a rendered frame) would dilute the mean by a quarter.
Difference compare_rgb(const Image &a, const Image &b);
// |a - b| per channel, alpha 1, scaled by `gain` so small differences show.
Image difference_image(const Image &a, const Image &b, float gain);

// The exact sRGB transfer function, as an 8-bit PNG would store the value.
float linear_to_srgb(float linear);
Image encode_srgb(
    const Image &linear);            // alpha unchanged, values clamped to [0, 1]; a display_encoded image only clamped
float srgb_to_linear(float encoded); // the inverse, for display-encoded values in [0, 1]

} // namespace atl::image

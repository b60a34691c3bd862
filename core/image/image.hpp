// Images as the host handles them: RGBA, 32-bit float, rows top to bottom; read and written
// only through OpenImageIO.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace atl::image {

class ImageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct Image {
    uint32_t width = 0, height = 0;
    std::vector<float> pixels; // width * height * 4
    float *at(uint32_t x, uint32_t y) { return &pixels[(static_cast<size_t>(y) * width + x) * 4]; }
    const float *at(uint32_t x, uint32_t y) const { return &pixels[(static_cast<size_t>(y) * width + x) * 4]; }
};

// Writes atomically: a temporary file in the same folder, then rename, so a reader never sees
// half an image and a failed write leaves an older file intact. PNG, JPEG and TIFF (8-bit)
// get sRGB-encoded values clamped to [0, 1]; EXR and HDR keep linear floats (EXR as half).
void write_image(const std::string &path, const Image &image);

// Reads any format OpenImageIO knows, expanding grey and RGB to RGBA (alpha 1). Values are as
// stored (PNG stays sRGB-encoded, in [0, 1]).
Image read_image(const std::string &path);

// Magnum's CompareImage: the largest and the mean absolute per-channel difference.
struct Difference {
    float max = 0;
    double mean = 0;
};
Difference compare(const Image &a, const Image &b); // throws ImageError on a size mismatch

// The exact sRGB transfer function, as an 8-bit PNG would store the value.
float linear_to_srgb(float linear);
Image encode_srgb(const Image &linear); // alpha unchanged, values clamped to [0, 1]

} // namespace atl::image

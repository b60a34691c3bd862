// The hardened image reader against hostile files: PngSuite's corrupt x*.png, and EXR/TIFF
// files damaged here (truncated, a 2^31-pixel data window, corrupted blocks, wrong extension).
// Each must give a named ImageError quickly, never a crash or a huge allocation.
#include "image/image.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using atl::image::ImageError;
using atl::image::ImageErrorKind;

namespace {

fs::path pngsuite() { return fs::path(ATOLL_SOURCE_DIR) / "tests/data/pngsuite"; }

fs::path temp_dir() {
    const fs::path d = fs::temp_directory_path() / ("atoll-image-reader-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
}

std::string bytes_of(const fs::path &p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}
void write_bytes(const fs::path &p, const std::string &b) { std::ofstream(p, std::ios::binary) << b; }

// A small valid image written through the host's own writer.
fs::path make_image(const std::string &name, uint32_t w = 64, uint32_t h = 48) {
    atl::image::Image im;
    im.width = w, im.height = h;
    im.pixels.resize(size_t(w) * h * 4);
    for (size_t k = 0; k < im.pixels.size(); ++k) im.pixels[k] = float((k * 7919) % 1000) / 1000.0f;
    const fs::path p = temp_dir() / name;
    atl::image::write_image(p.string(), im);
    return p;
}

ImageErrorKind kind_of(const fs::path &p, std::string *message = nullptr) {
    const auto start = std::chrono::steady_clock::now();
    try {
        atl::image::read_raw(p.string());
    } catch (const ImageError &e) {
        EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5)) << p;
        EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << "message must name the file";
        if (message) *message = e.what();
        return e.kind();
    }
    return ImageErrorKind::other; // "no error": callers expect a specific kind
}

} // namespace

TEST(ImageReaderTest, EveryCorruptPngSuiteFileGivesANamedError) {
    ASSERT_TRUE(fs::exists(pngsuite())) << "no PngSuite at " << pngsuite();
    int seen = 0;
    for (const auto &e : fs::directory_iterator(pngsuite())) {
        const std::string name = e.path().filename().string();
        if (name.size() < 5 || name[0] != 'x' || e.path().extension() != ".png") continue;
        ++seen;
        std::string message;
        const auto k = kind_of(e.path(), &message);
        EXPECT_TRUE(k == ImageErrorKind::corrupt_header || k == ImageErrorKind::corrupt_pixels ||
                    k == ImageErrorKind::unknown_format)
            << name << " gave kind " << atl::image::kind_name(k) << ": " << message;
    }
    EXPECT_GE(seen, 10);
}

TEST(ImageReaderTest, ValidPngSuiteFilesRead16BitGreyAsNormalisedFloats) {
    ASSERT_TRUE(fs::exists(pngsuite()));
    const auto im = atl::image::read_raw((pngsuite() / "basn0g16.png").string());
    EXPECT_EQ(im.bits, 16u);
    EXPECT_EQ(im.channels, 1u);
    for (float v : im.pixels) ASSERT_TRUE(v >= 0.0f && v <= 1.0f);
    const auto one = atl::image::read_raw((pngsuite() / "basn2c08.png").string(), 1);
    EXPECT_EQ(one.channels, 1u);
    EXPECT_EQ(one.file_channels, 3u);
}

TEST(ImageReaderTest, MissingFileAndBadChannelAreNamed) {
    EXPECT_EQ(kind_of(temp_dir() / "nope.png"), ImageErrorKind::not_found);
    const auto p = make_image("rgba.png");
    EXPECT_THROW(
        try { atl::image::read_raw(p.string(), 7); } catch (const ImageError &e) {
            EXPECT_EQ(e.kind(), ImageErrorKind::bad_channel);
            throw;
        },
        ImageError);
}

TEST(ImageReaderTest, TruncatedExrAndTiffAreNamed) {
    for (const char *name : {"t.exr", "t.tif"}) {
        const auto p = make_image(name, 256, 256);
        const std::string b = bytes_of(p);
        write_bytes(p, b.substr(0, b.size() / 3));
        const auto k = kind_of(p);
        EXPECT_TRUE(k == ImageErrorKind::corrupt_pixels || k == ImageErrorKind::corrupt_header)
            << name << ": " << atl::image::kind_name(k);
    }
}

TEST(ImageReaderTest, ExrDeclaring2To31PixelsWideIsRefusedBeforeReading) {
    const auto p = make_image("huge.exr");
    std::string b = bytes_of(p);
    const std::string key = std::string("dataWindow\0box2i\0", 17);
    const size_t at = b.find(key);
    ASSERT_NE(at, std::string::npos);
    int32_t box[4] = {0, 0, 0x7ffffffe, 47}; // xMin, yMin, xMax, yMax: 2^31 - 1 columns
    std::memcpy(&b[at + key.size() + 4], box, sizeof box);
    write_bytes(p, b);
    const auto k = kind_of(p);
    EXPECT_TRUE(k == ImageErrorKind::too_large || k == ImageErrorKind::corrupt_header ||
                k == ImageErrorKind::out_of_memory)
        << atl::image::kind_name(k);
}

TEST(ImageReaderTest, TiffDeclaringHugeSizeIsRefused) {
    const auto p = make_image("huge.tif");
    std::string b = bytes_of(p);
    ASSERT_EQ(b.substr(0, 2), "II"); // little-endian on this machine class
    uint32_t ifd;
    std::memcpy(&ifd, &b[4], 4);
    uint16_t count;
    std::memcpy(&count, &b[ifd], 2);
    for (uint16_t e = 0; e < count; ++e) {
        char *entry = &b[ifd + 2 + 12 * e];
        uint16_t tag;
        std::memcpy(&tag, entry, 2);
        if (tag == 256 || tag == 257) { // ImageWidth, ImageLength -> LONG 0x40000000
            const uint16_t type = 4;
            const uint32_t one = 1, big = 0x40000000u;
            std::memcpy(entry + 2, &type, 2);
            std::memcpy(entry + 4, &one, 4);
            std::memcpy(entry + 8, &big, 4);
        }
    }
    write_bytes(p, b);
    const auto k = kind_of(p);
    EXPECT_TRUE(k == ImageErrorKind::too_large || k == ImageErrorKind::corrupt_header) << atl::image::kind_name(k);
}

TEST(ImageReaderTest, CorruptedExrBlocksAreNamedOrDecodeWithoutCrashing) {
    const auto p = make_image("blocks.exr", 256, 256);
    std::string b = bytes_of(p);
    for (size_t k = b.size() / 2; k < b.size(); k += 97) b[k] = char(b[k] ^ 0x5a);
    write_bytes(p, b);
    try {
        const auto im = atl::image::read_raw(p.string());
        EXPECT_EQ(im.width, 256u); // decoders may accept garbage pixels; sizes still hold
    } catch (const ImageError &e) {
        EXPECT_TRUE(e.kind() == ImageErrorKind::corrupt_pixels || e.kind() == ImageErrorKind::corrupt_header)
            << e.what();
    }
}

TEST(ImageReaderTest, ExtensionIsNotTrustedDamagedExrNamedBinIsADamagedExr) {
    const auto exr = make_image("x.exr", 128, 128);
    std::string b = bytes_of(exr);
    const fs::path bin = temp_dir() / "damaged.bin";
    write_bytes(bin, b.substr(0, b.size() / 4));
    std::string message;
    const auto k = kind_of(bin, &message);
    EXPECT_NE(k, ImageErrorKind::unknown_format);
    EXPECT_NE(message.find("openexr"), std::string::npos) << message;
    // And a valid one under a wrong name reads fine.
    const fs::path png_named_exr = temp_dir() / "really-a-png.exr";
    fs::copy_file(make_image("p.png"), png_named_exr, fs::copy_options::overwrite_existing);
    EXPECT_EQ(atl::image::read_raw(png_named_exr.string()).format, "png");
    write_bytes(temp_dir() / "text.png", "hello, not an image");
    EXPECT_EQ(kind_of(temp_dir() / "text.png"), ImageErrorKind::unknown_format);
}

TEST(ImageReaderTest, LimitsAreConfigurable) {
    const auto p = make_image("limits.png", 64, 48);
    atl::image::ReadLimits tight;
    tight.max_pixels = 1000;
    EXPECT_THROW(atl::image::read_raw(p.string(), atl::image::all_channels, tight), ImageError);
    tight.max_pixels = 1 << 20;
    tight.max_bytes = 100;
    EXPECT_THROW(atl::image::read_raw(p.string(), atl::image::all_channels, tight), ImageError);
}

TEST(ImageReaderTest, RawBytesQuotedByTheDecoderAreEscaped) {
    // OpenEXR quotes a channel name from the header, here an invalid UTF-8 byte and the start of
    // a terminal escape sequence ("The x subsampling factor for the \"...\" channel is invalid").
    const std::string header("\x76\x2f\x31\x01\x02\0\0\0channels\0chlist\0\x05\0\0\0\xff\x1b[31m", 33);
    const fs::path p = temp_dir() / "raw-channel-name.exr";
    write_bytes(p, header + std::string(30, '\0'));
    std::string message;
    EXPECT_EQ(kind_of(p, &message), ImageErrorKind::corrupt_header);
    EXPECT_NE(message.find("\\xff\\x1b[31"), std::string::npos) << message;
    for (const char c : message)
        EXPECT_TRUE(c >= 0x20 && c < 0x7f) << "raw byte " << int(static_cast<unsigned char>(c));
}

TEST(ImageReaderTest, PngKeepsColourUnderPartialAlpha) {
    // OpenImageIO's default divides colour by alpha on write and multiplies on read; an image
    // with alpha 0.5 must come back as it was written (to 8-bit sRGB precision) instead.
    atl::image::Image img{2, 1, {0.5f, 0.25f, 0.1f, 0.5f, 0.8f, 0.2f, 0.05f, 0.0f}};
    const auto path = temp_dir() / "half-alpha.png";
    atl::image::write_image(path.string(), img);
    const auto back = atl::image::read_image(path.string());
    const auto expected = atl::image::encode_srgb(img);
    ASSERT_EQ(back.pixels.size(), expected.pixels.size());
    for (size_t i = 0; i < back.pixels.size(); ++i)
        EXPECT_NEAR(back.pixels[i], expected.pixels[i], 0.5 / 255.0 + 1e-6) << "value " << i;
}

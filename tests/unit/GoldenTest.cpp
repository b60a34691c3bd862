// The golden comparison every image test uses (tests/gl/golden.hpp), on files written here: it
// passes an image equal to its golden, fails one pixel off by more than the max or a whole image
// off by more than the mean, names the golden, both differences and the files it wrote, and
// counts alpha only when asked.
#include "golden.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;
using atl::test::Channels;
using atl::test::compare_golden;
using atl::test::compare_golden_png;

namespace {

fs::path work_dir() {
    const fs::path d = fs::temp_directory_path() / ("atoll-golden-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
}

atl::image::Image gradient() {
    atl::image::Image im;
    im.width = 16, im.height = 8;
    im.pixels.resize(size_t(im.width) * im.height * 4);
    for (uint32_t y = 0; y < im.height; ++y)
        for (uint32_t x = 0; x < im.width; ++x) {
            float *p = im.at(x, y);
            p[0] = float(x) / 15.0f, p[1] = float(y) / 7.0f, p[2] = 0.25f, p[3] = 1.0f;
        }
    return im;
}

} // namespace

TEST(GoldenTest, EqualPassesAndADifferentPixelFailsNamingEverything) {
    const fs::path golden = work_dir() / "gradient.png";
    atl::image::write_image(golden.string(), gradient());
    // Limits of a hundredth of a step: what float rounding of the decode leaves.
    const auto same = compare_golden(gradient(), golden, 0.01f, 0.01);
    EXPECT_TRUE(same.pass) << same.message;

    auto changed = gradient();
    changed.at(3, 2)[1] += 0.2f;
    const auto r = compare_golden(changed, golden, 1.5f, 0.1);
    EXPECT_FALSE(r.pass);
    EXPECT_GT(r.diff.max * 255.0f, 1.5f);
    for (const std::string &part :
         std::vector<std::string>{golden.string(), "max ", "(limit 1.5)", "mean ", "(limit 0.100)"})
        EXPECT_NE(r.message.find(part), std::string::npos) << part << " is not in: " << r.message;
    const fs::path failures = fs::path(ATOLL_BINARY_DIR) / "golden-failures";
    for (const char *file : {"gradient.actual.png", "gradient.diff.png"}) {
        EXPECT_TRUE(fs::exists(failures / file)) << file;
        EXPECT_NE(r.message.find((failures / file).string()), std::string::npos) << r.message;
    }
    // One pixel passes a mean limit that a whole-image shift fails.
    EXPECT_TRUE(compare_golden(changed, golden, 255.0f, 0.5, true).pass);
    auto shifted = gradient();
    for (size_t k = 0; k < shifted.pixels.size(); k += 4) shifted.pixels[k + 2] = 0.3f;
    const auto mean = compare_golden(shifted, golden, 255.0f, 0.5, true);
    EXPECT_FALSE(mean.pass) << mean.message;
    EXPECT_EQ(mean.message.find("golden-failures"), std::string::npos) << "quiet writes nothing: " << mean.message;
}

TEST(GoldenTest, AlphaCountsOnlyWhenAsked) {
    const fs::path golden = work_dir() / "alpha.png";
    atl::image::write_image(golden.string(), gradient());
    auto translucent = gradient();
    for (size_t k = 3; k < translucent.pixels.size(); k += 4) translucent.pixels[k] = 0.5f;
    EXPECT_TRUE(compare_golden(translucent, golden, 0.01f, 0.01, true, Channels::rgb).pass);
    EXPECT_FALSE(compare_golden(translucent, golden, 0.01f, 0.01, true, Channels::rgba).pass);
}

TEST(GoldenTest, AScreenshotIsComparedAsStored) {
    const fs::path golden = work_dir() / "shot_golden.png", shot = work_dir() / "shot.png";
    atl::image::write_image(golden.string(), gradient());
    fs::copy_file(golden, shot, fs::copy_options::overwrite_existing);
    const auto r = compare_golden_png(shot, golden, 0.0f, 0.0, false, Channels::rgba);
    EXPECT_TRUE(r.pass) << r.message;
}

// The one golden-image comparison of every test (Magnum's CompareImage: a max and a mean
// threshold, in 8-bit steps). GL-free, so the window tier uses it too.
//
// A golden is an 8-bit sRGB PNG. A rendered frame (linear) is encoded and rounded as the PNG
// would store it; a screenshot is compared as stored. ATOLL_UPDATE_GOLDENS=1 rewrites the golden
// instead. On a failure the actual image and a difference image (x8) go to
// <build>/golden-failures/ and the message names them; `quiet` leaves them out (mutation
// checks, which expect to fail). Every golden comes with mutations that must fail it: a golden
// that still matches with its feature switched off shows nothing.
#pragma once

#include "image/image.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>

namespace atl::test {

struct GoldenResult {
    bool pass;
    image::Difference diff;
    std::string message;
};

// RGB unless the golden's alpha is part of what it shows.
enum class Channels { rgb, rgba };

namespace detail {
// `stored`: the image as its PNG holds it; `write_actual` writes that PNG to a path.
inline GoldenResult compare_stored(const image::Image &stored,
                                   const std::function<void(const std::string &)> &write_actual,
                                   const std::filesystem::path &golden, float max_255, double mean_255, bool quiet,
                                   Channels channels) {
    if (std::getenv("ATOLL_UPDATE_GOLDENS")) {
        write_actual(golden.string());
        return {true, {}, "golden image written to " + golden.string()};
    }
    const auto expected = image::read_image(golden.string());
    GoldenResult r{false,
                   channels == Channels::rgba ? image::compare(stored, expected) : image::compare_rgb(stored, expected),
                   {}};
    char text[400];
    std::snprintf(text, sizeof text, "%s: max %.1f/255 (limit %.1f), mean %.3f/255 (limit %.3f)",
                  golden.string().c_str(), r.diff.max * 255.0f, max_255, r.diff.mean * 255.0, mean_255);
    r.message = text;
    r.pass = r.diff.max * 255.0f <= max_255 && r.diff.mean * 255.0 <= mean_255;
    if (!r.pass && !quiet) {
        const auto dir = std::filesystem::path(ATOLL_BINARY_DIR) / "golden-failures";
        std::filesystem::create_directories(dir);
        const auto actual = dir / (golden.stem().string() + ".actual.png");
        const auto diff = dir / (golden.stem().string() + ".diff.png");
        write_actual(actual.string());
        image::write_image(diff.string(), image::difference_image(stored, expected, 8.0f));
        r.message += "; actual " + actual.string() + ", difference x8 " + diff.string();
    }
    return r;
}
} // namespace detail

// A rendered frame (linear, as read from a GL resource) against its golden.
inline GoldenResult compare_golden(const image::Image &linear, const std::filesystem::path &golden, float max_255,
                                   double mean_255, bool quiet = false, Channels channels = Channels::rgb) {
    auto srgb = image::encode_srgb(linear);
    for (float &v : srgb.pixels) v = std::round(v * 255.0f) / 255.0f;
    return detail::compare_stored(
        srgb, [&](const std::string &path) { image::write_image(path, linear); }, golden, max_255, mean_255, quiet,
        channels);
}

// A PNG written by a program (a screenshot) against its golden.
inline GoldenResult compare_golden_png(const std::filesystem::path &png, const std::filesystem::path &golden,
                                       float max_255, double mean_255, bool quiet = false,
                                       Channels channels = Channels::rgb) {
    return detail::compare_stored(
        image::read_image(png.string()),
        [&](const std::string &path) {
            std::filesystem::copy_file(png, path, std::filesystem::copy_options::overwrite_existing);
        },
        golden, max_255, mean_255, quiet, channels);
}

} // namespace atl::test

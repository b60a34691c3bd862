// compare: one image against a reference, as the golden tests compare (RGB only, Magnum's
// max and mean thresholds in 1/255), for scripts and for plugins tested outside the tree.
#include "commands/commands.hpp"

#include "image/image.hpp"

#include <cmath>
#include <cstdio>

namespace atl::cli {

int cmd_compare(const Options &o) {
    const double max_limit = o.max_difference.value_or(0), mean_limit = o.mean_difference.value_or(0);
    if (max_limit < 0 || mean_limit < 0)
        throw UsageError("--max and --mean are limits in 1/255 and cannot be negative");
    const auto actual = image::read_image(o.file);
    const auto expected = image::read_image(o.reference);
    if (actual.width != expected.width || actual.height != expected.height)
        throw std::runtime_error(o.file + " is " + std::to_string(actual.width) + "x" + std::to_string(actual.height) +
                                 " but " + o.reference + " is " + std::to_string(expected.width) + "x" +
                                 std::to_string(expected.height) + "; render at the reference's size (--size)");
    const auto d = image::compare_rgb(actual, expected);
    const double max_255 = d.max * 255.0, mean_255 = d.mean * 255.0;
    // NaN compares false both ways: a NaN difference must fail, never pass.
    const bool pass = max_255 <= max_limit && mean_255 <= mean_limit;
    std::printf("%s against %s: max %.2f/255 (limit %.2f), mean %.4f/255 (limit %.4f): %s\n", o.file.c_str(),
                o.reference.c_str(), max_255, max_limit, mean_255, mean_limit, pass ? "pass" : "FAIL");
    if (!o.output.empty()) {
        image::write_image(o.output, image::difference_image(actual, expected, 8.0f));
        std::printf("difference x8: %s\n", o.output.c_str());
    }
    return pass ? 0 : 1;
}

} // namespace atl::cli

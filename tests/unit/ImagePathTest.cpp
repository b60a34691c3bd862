// The path rule of the host's image and file services (host/image_suite.hpp): a plugin-given
// path stays inside its root folder, whatever it spells.
#include "host/image_suite.hpp"
#include "image/image.hpp"

#include <gtest/gtest.h>

#include <filesystem>

TEST(ImagePathTest, PathsThatEscapeTheirFolderAreRefused) {
    const std::filesystem::path root = std::filesystem::temp_directory_path() / "atoll-image-path";
    for (const char *bad : {"/etc/passwd", "../x.png", "a/../../x.png", "", "a\\b.png", "scene:../x.png"}) {
        EXPECT_THROW(atl::host::resolve_image_path(bad, root, {}), atl::image::ImageError) << bad;
    }
    EXPECT_NO_THROW(atl::host::resolve_image_path("assets/island.png", root, {}));
}

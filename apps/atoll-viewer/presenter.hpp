// Shows the host's output texture in the window and reads the window back for screenshots.
#pragma once

#include "image/image.hpp"

#include <cstdint>

namespace atl::viewer {

class Presenter {
public:
    Presenter(); // needs the window's context current; throws naming the shader that failed
    ~Presenter();
    Presenter(const Presenter &) = delete;
    Presenter &operator=(const Presenter &) = delete;

    // Draws `texture` (linear RGB, any size) over the whole default framebuffer, sRGB-encoded
    // as the PNG writer would; texture 0 clears to a dark grey.
    // display_encoded: the texture holds sRGB-encoded values (display.color), shown as they are.
    void present(uint32_t texture, uint32_t width, uint32_t height, bool display_encoded = false);

    // The default framebuffer's back buffer, rows top to bottom, as linear values, so that
    // image::write_image stores the bytes the window shows.
    static image::Image read_window(uint32_t width, uint32_t height);

private:
    uint32_t program_ = 0, vao_ = 0;
};

} // namespace atl::viewer

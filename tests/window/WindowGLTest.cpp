// A real GLFW window (under Xvfb in CI): GL 4.5 core, the host's loader, pixels on screen.
#include "gl/glfw_window.hpp"

#include <glad/gl.h>
#include <gtest/gtest.h>

TEST(WindowGLTest, OpensCoreContextAndPresents) {
    auto window = atl::gl::create_window("atoll window test", 64, 48, true);
    GLint major = 0, minor = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    EXPECT_GE(major * 10 + minor, 45);
    const auto [w, h] = window->framebuffer_size();
    EXPECT_EQ(w, 64u);
    EXPECT_EQ(h, 48u);
    glClearColor(0.25f, 0.5f, 0.75f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    unsigned char pixel[4] = {};
    glReadPixels(10, 10, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, pixel);
    EXPECT_NEAR(pixel[0], 64, 1);
    EXPECT_NEAR(pixel[1], 128, 1);
    EXPECT_NEAR(pixel[2], 191, 1);
    window->swap_buffers();
    window->poll_events();
    EXPECT_FALSE(window->should_close());
}

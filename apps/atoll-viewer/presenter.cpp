#include "presenter.hpp"

#include <glad/gl.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace atl::viewer {
namespace {

const char *const k_vertex = R"(#version 450 core
out vec2 v_uv;
void main() {
    vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
    v_uv = p;
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
})";

// The exact sRGB curve, as image::linear_to_srgb, so the window and `atoll render` agree.
const char *const k_fragment = R"(#version 450 core
in vec2 v_uv;
out vec4 o_color;
layout(binding = 0) uniform sampler2D u_image;
uniform bool u_display_encoded; // display.color is sRGB already: encoding it again would wash it out
void main() {
    vec3 c = clamp(texture(u_image, v_uv).rgb, 0.0, 1.0);
    vec3 encoded = u_display_encoded ? c : mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
    o_color = vec4(encoded, 1.0);
})";

GLuint compile(GLenum stage, const char *source, const char *what) {
    const GLuint s = glCreateShader(stage);
    glShaderSource(s, 1, &source, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[2048] = {};
        glGetShaderInfoLog(s, sizeof log, nullptr, log);
        glDeleteShader(s);
        throw std::runtime_error(std::string("atoll-viewer: the built-in ") + what +
                                 " shader of the presenter failed to compile (driver bug?): " + log);
    }
    return s;
}

float srgb_to_linear(float s) { return s <= 0.04045f ? s / 12.92f : std::pow((s + 0.055f) / 1.055f, 2.4f); }

} // namespace

Presenter::Presenter() {
    const GLuint vs = compile(GL_VERTEX_SHADER, k_vertex, "vertex");
    const GLuint fs = compile(GL_FRAGMENT_SHADER, k_fragment, "fragment");
    program_ = glCreateProgram();
    glAttachShader(program_, vs);
    glAttachShader(program_, fs);
    glLinkProgram(program_);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(program_, GL_LINK_STATUS, &ok);
    if (!ok) throw std::runtime_error("atoll-viewer: the presenter's program failed to link");
    glCreateVertexArrays(1, &vao_);
}

Presenter::~Presenter() {
    glDeleteVertexArrays(1, &vao_);
    glDeleteProgram(program_);
}

void Presenter::present(uint32_t texture, uint32_t width, uint32_t height, bool display_encoded) {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, static_cast<GLsizei>(width), static_cast<GLsizei>(height));
    // Plugins may leave any state behind; the blit needs none of it.
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_FRAMEBUFFER_SRGB);
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glClearColor(0.12f, 0.12f, 0.13f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    if (!texture) return;
    glUseProgram(program_);
    glProgramUniform1i(program_, glGetUniformLocation(program_, "u_display_encoded"), display_encoded ? 1 : 0);
    glBindTextureUnit(0, texture);
    glBindVertexArray(vao_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
    glBindTextureUnit(0, 0);
    glUseProgram(0);
}

image::Image Presenter::read_window(uint32_t width, uint32_t height) {
    std::vector<unsigned char> bytes(static_cast<size_t>(width) * height * 4);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glReadBuffer(GL_BACK);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, static_cast<GLsizei>(width), static_cast<GLsizei>(height), GL_RGBA, GL_UNSIGNED_BYTE,
                 bytes.data());
    image::Image out;
    out.width = width;
    out.height = height;
    out.pixels.resize(bytes.size());
    float table[256];
    for (int k = 0; k < 256; ++k) table[k] = srgb_to_linear(static_cast<float>(k) / 255.0f);
    for (uint32_t y = 0; y < height; ++y) { // GL's first row is the bottom one
        const unsigned char *row = &bytes[static_cast<size_t>(height - 1 - y) * width * 4];
        float *dst = out.at(0, y);
        for (uint32_t x = 0; x < width * 4; ++x) dst[x] = (x % 4 == 3) ? 1.0f : table[row[x]];
    }
    return out;
}

} // namespace atl::viewer

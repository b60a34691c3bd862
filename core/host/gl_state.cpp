#include "host/gl_state.hpp"

#include <glad/gl.h>

#include <cstdio>
#include <iterator>
#include <tuple>

#include <cstdlib>
#include <cstring>

namespace atl::host {

namespace {

struct Capability {
    GLenum cap;
    const char *name;
};
constexpr Capability k_capabilities[] = {
    {GL_DEPTH_TEST, "GL_DEPTH_TEST"},
    {GL_BLEND, "GL_BLEND"},
    {GL_CULL_FACE, "GL_CULL_FACE"},
    {GL_SCISSOR_TEST, "GL_SCISSOR_TEST"},
    {GL_STENCIL_TEST, "GL_STENCIL_TEST"},
    {GL_POLYGON_OFFSET_FILL, "GL_POLYGON_OFFSET_FILL"},
    {GL_POLYGON_OFFSET_LINE, "GL_POLYGON_OFFSET_LINE"},
    {GL_DEPTH_CLAMP, "GL_DEPTH_CLAMP"},
};
static_assert(std::size(k_capabilities) == std::tuple_size_v<decltype(GlState::enabled)>);

int get_int(GLenum what) {
    GLint v = 0;
    glGetIntegerv(what, &v);
    return v;
}

std::string hex(int value) {
    char text[16];
    std::snprintf(text, sizeof text, "0x%04X", static_cast<unsigned>(value));
    return text;
}

} // namespace

GlState GlState::capture() {
    GlState s;
    for (size_t k = 0; k < s.enabled.size(); ++k) s.enabled[k] = glIsEnabled(k_capabilities[k].cap);
    GLboolean mask[4] = {};
    glGetBooleanv(GL_DEPTH_WRITEMASK, mask);
    s.depth_mask = mask[0];
    glGetBooleanv(GL_COLOR_WRITEMASK, mask);
    for (int k = 0; k < 4; ++k) s.color_mask[k] = mask[k];
    s.depth_func = get_int(GL_DEPTH_FUNC);
    s.cull_face = get_int(GL_CULL_FACE_MODE);
    s.front_face = get_int(GL_FRONT_FACE);
    s.blend_func = {get_int(GL_BLEND_SRC_RGB), get_int(GL_BLEND_DST_RGB), get_int(GL_BLEND_SRC_ALPHA),
                    get_int(GL_BLEND_DST_ALPHA)};
    s.blend_equation = {get_int(GL_BLEND_EQUATION_RGB), get_int(GL_BLEND_EQUATION_ALPHA)};
    GLint modes[2] = {};
    glGetIntegerv(GL_POLYGON_MODE, modes); // core profile: both faces share one mode
    s.polygon_mode = {modes[0], modes[1] ? modes[1] : modes[0]};
    glGetFloatv(GL_POLYGON_OFFSET_FACTOR, &s.polygon_offset_factor);
    glGetFloatv(GL_POLYGON_OFFSET_UNITS, &s.polygon_offset_units);
    s.program = get_int(GL_CURRENT_PROGRAM);
    s.vertex_array = get_int(GL_VERTEX_ARRAY_BINDING);
    s.active_texture = get_int(GL_ACTIVE_TEXTURE);
    return s;
}

void apply_baseline_state() {
    for (const auto &c : k_capabilities) glDisable(c.cap);
    glDepthMask(GL_TRUE);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthFunc(GL_LESS);
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);
    glBlendFunc(GL_ONE, GL_ZERO);
    glBlendEquation(GL_FUNC_ADD);
    glPolygonOffset(0.0f, 0.0f);
    glUseProgram(0);
    glBindVertexArray(0);
    glActiveTexture(GL_TEXTURE0);
}

std::string describe_changes(const GlState &a, const GlState &b) {
    std::string out;
    auto add = [&](const std::string &what) { out += (out.empty() ? "" : ", ") + what; };
    auto value = [&](const char *name, int before, int after) {
        if (before != after) add(std::string(name) + " " + hex(after) + " (found " + hex(before) + ")");
    };
    for (size_t k = 0; k < a.enabled.size(); ++k)
        if (a.enabled[k] != b.enabled[k])
            add(std::string(k_capabilities[k].name) +
                (b.enabled[k] ? " enabled (found disabled)" : " disabled (found enabled)"));
    if (a.depth_mask != b.depth_mask) add(std::string("glDepthMask ") + (b.depth_mask ? "GL_TRUE" : "GL_FALSE"));
    if (a.color_mask != b.color_mask) add("glColorMask changed");
    value("GL_DEPTH_FUNC", a.depth_func, b.depth_func);
    value("GL_CULL_FACE_MODE", a.cull_face, b.cull_face);
    value("GL_FRONT_FACE", a.front_face, b.front_face);
    if (a.blend_func != b.blend_func) add("glBlendFunc changed");
    if (a.blend_equation != b.blend_equation) add("glBlendEquation changed");
    value("GL_POLYGON_MODE", a.polygon_mode[0], b.polygon_mode[0]);
    if (a.polygon_offset_factor != b.polygon_offset_factor || a.polygon_offset_units != b.polygon_offset_units)
        add("glPolygonOffset changed");
    if (a.program != b.program) add("program " + std::to_string(b.program) + " still bound (glUseProgram(0))");
    if (a.vertex_array != b.vertex_array)
        add("vertex array " + std::to_string(b.vertex_array) + " still bound (glBindVertexArray(0))");
    value("GL_ACTIVE_TEXTURE", a.active_texture, b.active_texture);
    return out;
}

bool gl_state_checks_enabled() {
    const char *env = std::getenv("ATOLL_CHECK_GL_STATE");
    return !(env && std::strcmp(env, "0") == 0);
}

} // namespace atl::host

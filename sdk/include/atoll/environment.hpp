// The environment contract: light from the sky (or an HDR file the sky loads) for lit passes,
// part of the installed SDK. Published by org.atoll.sky, or any plugin that offers the same
// resources. See docs/writing-a-plugin.md, "Light from the environment".
//
//   resources  "environment.irradiance" ATOLL_FORMAT_BUFFER, sizeof(Block): Header, then the
//                                        radiance's 9 SH coefficients (atoll/environment.glsl)
//              "environment.specular"   RGBA16F cube map with mips (ATOLL_RESOURCE_CUBE): level k
//                                        prefiltered with GGX for perceptual roughness k/(levels-1)
//              "environment.brdf"       RGBA16F 2D table of the split sum's (A, B) in .rg
//   bindings   k_binding (uniform buffer), k_specular_unit and k_brdf_unit (texture units)
//   GLSL       atoll/common.glsl, atoll/environment.glsl, atoll/environment_block.glsl; the
//              define ATOLL_ENVIRONMENT (defines()) compiles the environment in
//   version    Header::layout_version == k_layout_version, checked by Bindings::bind
//
// A lit pass lists k_optional_reads as optional reads; each frame:
//     const bool env = atl::environment::available(ctx);
//     program = env ? lit_with_environment : lit;     // built with defines(env), on first use
//     if (env) environment.bind(ctx);  ... draw ...  environment.unbind();
// Without the resources the pass uses its own ambient term and compiles no environment code.
// Header-only; GL through the including plugin's own glad.
#ifndef ATOLL_ENVIRONMENT_HPP
#define ATOLL_ENVIRONMENT_HPP

#include "atoll/glsl.hpp"
#include "atoll/plugin.hpp"

#define ATOLL_FN inline
namespace atl::glsl {
#include "atoll/environment.glsl"
} // namespace atl::glsl
#undef ATOLL_FN

#include <glad/gl.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace atl::environment {

constexpr uint32_t k_layout_version = 1;

// Mirrors the block `AtollEnvironment` of atoll/environment_block.glsl (std140).
struct Header {
    uint32_t layout_version;  // k_layout_version: a reader built for another refuses the buffer
    uint32_t specular_levels; // mip levels of "environment.specular"
    uint32_t cube_size;       // its level 0's width
    uint32_t samples;         // GGX samples per texel the prefilter took
};
struct Block {
    Header header;
    float sh[9][4]; // radiance SH coefficient i: rgb, then 0
};
static_assert(sizeof(Header) == 16);
static_assert(offsetof(Block, sh) == 16 && sizeof(Block) == 160);

constexpr uint32_t k_binding = 7;        // ATOLL_ENVIRONMENT_BINDING
constexpr uint32_t k_specular_unit = 10; // ATOLL_ENVIRONMENT_SPECULAR_UNIT
constexpr uint32_t k_brdf_unit = 11;     // ATOLL_ENVIRONMENT_BRDF_UNIT

inline const std::vector<std::string> k_optional_reads = {"environment.irradiance", "environment.specular",
                                                          "environment.brdf"};

// Whether the environment exists this frame (all three resources).
inline bool available(const atl::PassContext &ctx) {
    return ctx.buffer("environment.irradiance") && ctx.texture("environment.specular") &&
           ctx.texture("environment.brdf");
}

inline std::string defines(bool environment) { return environment ? "#define ATOLL_ENVIRONMENT 1\n" : ""; }

// Binds the block and the two textures (trilinear, seamless across cube faces) at their fixed
// numbers; unbind() restores what it bound.
class Bindings {
public:
    // Throws atl::Error naming both versions when the block has a layout this plugin was not
    // built for (checked when the buffer first appears).
    void bind(const atl::PassContext &ctx) {
        const GLuint buffer = ctx.buffer("environment.irradiance");
        if (buffer != checked_) {
            Header head{};
            glGetNamedBufferSubData(buffer, 0, sizeof head, &head);
            if (head.layout_version != k_layout_version)
                throw atl::Error("environment.irradiance has environment layout version " +
                                 std::to_string(head.layout_version) + ", but this plugin reads version " +
                                 std::to_string(k_layout_version) +
                                 "; rebuild it against the SDK of the sky plugin in use");
            checked_ = buffer;
        }
        if (!sampler_) {
            glCreateSamplers(1, &sampler_);
            glSamplerParameteri(sampler_, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
            glSamplerParameteri(sampler_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
            for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
                glSamplerParameteri(sampler_, wrap, GL_CLAMP_TO_EDGE);
        }
        glBindBufferBase(GL_UNIFORM_BUFFER, k_binding, buffer);
        glBindTextureUnit(k_specular_unit, ctx.texture("environment.specular"));
        glBindSampler(k_specular_unit, sampler_);
        glBindTextureUnit(k_brdf_unit, ctx.texture("environment.brdf"));
        // Filtering across cube faces is global state in core GL: on while the pass draws.
        glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
    }
    void unbind() {
        glDisable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
        glBindBufferBase(GL_UNIFORM_BUFFER, k_binding, 0);
        glBindTextureUnit(k_specular_unit, 0);
        glBindSampler(k_specular_unit, 0);
        glBindTextureUnit(k_brdf_unit, 0);
    }
    ~Bindings() { glDeleteSamplers(1, &sampler_); }

private:
    GLuint sampler_ = 0;
    GLuint checked_ = 0; // the buffer whose layout version was checked
};

} // namespace atl::environment

#endif // ATOLL_ENVIRONMENT_HPP

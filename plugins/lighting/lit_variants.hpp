// For geometry plugins (primitives, terrain, ...): picks and binds what the lighting plugin
// offers this frame. Header-only, GL through the including plugin's own glad. Usage in a lit
// pass that lists k_optional_reads as optional reads:
//     const unsigned f = atl::lighting::features(ctx);        // what exists this frame
//     GLuint program = variants.get(f, [&](const std::string &defines) { return build(defines); });
//     bindings.bind(ctx, f);  ... draw ...
// Variants are built on first use, so a scene without lights or shadows never compiles them.
#pragma once

#include "atoll/plugin.hpp"

#include <glad/gl.h>

#include <array>
#include <string>
#include <vector>

namespace atl::lighting {

enum Feature : unsigned { k_lights = 1u, k_shadows = 2u };

inline const std::vector<std::string> k_optional_reads = {"lights.data", "shadow.maps"};

inline unsigned features(const atl::PassContext &ctx) {
    if (!ctx.buffer("lights.data")) return 0;
    return k_lights | (ctx.texture("shadow.maps") ? k_shadows : 0u);
}

inline std::string defines(unsigned f) {
    std::string d;
    if (f & k_lights) d += "#define ATOLL_LIGHTS 1\n";
    if (f & k_shadows) d += "#define ATOLL_SHADOWS 1\n";
    return d;
}

// One program per feature set, built lazily by `build(defines)`.
class Variants {
public:
    template <class Build> GLuint get(unsigned f, Build &&build) {
        if (!programs_[f]) programs_[f] = build(defines(f));
        return programs_[f];
    }
    ~Variants() {
        for (GLuint p : programs_) glDeleteProgram(p);
    }

private:
    std::array<GLuint, 4> programs_{};
};

// Binds lights.data at its fixed binding and the shadow maps' depth array, with a depth-compare
// sampler, at its fixed unit (shaders/atoll/lights_block.glsl); unbinds what it bound.
class Bindings {
public:
    void bind(const atl::PassContext &ctx, unsigned f) {
        if (f & k_lights) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, ctx.buffer("lights.data"));
        if (!(f & k_shadows)) return;
        if (!sampler_) {
            glCreateSamplers(1, &sampler_);
            glSamplerParameteri(sampler_, GL_TEXTURE_MIN_FILTER, GL_LINEAR); // 2x2 hardware PCF per tap
            glSamplerParameteri(sampler_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
            glSamplerParameteri(sampler_, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
            glSamplerParameteri(sampler_, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
            glSamplerParameteri(sampler_, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
            glSamplerParameteri(sampler_, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
        }
        glBindTextureUnit(6, ctx.texture("shadow.maps"));
        glBindSampler(6, sampler_);
    }
    void unbind() {
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, 0);
        glBindTextureUnit(6, 0);
        glBindSampler(6, 0);
    }
    ~Bindings() { glDeleteSamplers(1, &sampler_); }

private:
    GLuint sampler_ = 0;
};

} // namespace atl::lighting

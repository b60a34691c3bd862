// The tessellation contract: how a surface plugin tessellates with the policy a tessellation
// plugin (org.atoll.tessellation or any other that offers the same resource) publishes, part of
// the installed SDK. See docs/writing-a-plugin.md, "Tessellated surfaces".
//
//   resource   "tessellation.policy"  ATOLL_FORMAT_BUFFER, exactly k_bytes: one
//                                     AtollTessellationPolicy (metric, partition, levels, the
//                                     camera the factors are for), written every frame
//   binding    k_binding (uniform buffer), the block of atoll/tessellation_block.glsl
//   GLSL       atoll/common.glsl, atoll/tessellation.glsl (factors, frustum test),
//              atoll/tessellation_block.glsl; defines() gives ATOLL_TESSELLATION and
//              ATOLL_TESS_SPACING (the evaluation stage's spacing qualifier)
//   version    header.x == k_layout_version, checked by Policy::read
//
// A surface plugin lists k_optional_reads in a pass that runs before anything draws it (its
// colour pass, or a small pass of its own when its depth-phase drawable must tessellate the
// same way in the shadow pass), calls Policy::read(ctx) there, and draws its tessellated
// variant while present() is true, its plain mesh otherwise: a scene without a tessellation
// plugin compiles no tessellation shader. Factors come from the policy's camera (the main
// view) in every phase, so a shadow map sees the surface the camera sees; frustum culling
// uses the camera actually drawing. Header-only; GL through the including plugin's own glad.
#ifndef ATOLL_TESSELLATION_HPP
#define ATOLL_TESSELLATION_HPP

#include "atoll/glsl.hpp"
#include "atoll/plugin.hpp"

#define ATOLL_FN inline
namespace atl::glsl {
#include "atoll/tessellation.glsl"
} // namespace atl::glsl
#undef ATOLL_FN

#include <glad/gl.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace atl::tessellation {

using PolicyData = glsl::AtollTessellationPolicy;

constexpr uint32_t k_layout_version = 1;
constexpr uint32_t k_bytes = 80;
constexpr uint32_t k_binding = 4; // ATOLL_TESSELLATION_BINDING
inline const char *const k_resource = "tessellation.policy";
inline const std::vector<std::string> k_optional_reads = {"tessellation.policy"};

enum Metric : uint32_t { k_uniform = 0, k_distance = 1, k_screen = 2, k_deviation = 3 };
enum Partition : uint32_t { k_integer = 0, k_fractional_even = 1, k_fractional_odd = 2 };

static_assert(sizeof(PolicyData) == k_bytes, "std140 size of AtollTessellationPolicy is 80 bytes");
static_assert(offsetof(PolicyData, levels) == 16 && offsetof(PolicyData, distance) == 32);
static_assert(offsetof(PolicyData, screen) == 48 && offsetof(PolicyData, eye) == 64);

// The evaluation stage's layout qualifier for a partition mode (GLSL's names).
inline const char *spacing(uint32_t partition) {
    switch (partition) {
    case k_fractional_even: return "fractional_even_spacing";
    case k_fractional_odd: return "fractional_odd_spacing";
    default: return "equal_spacing";
    }
}

// Defines for a tessellated variant: ATOLL_TESSELLATION, and ATOLL_TESS_SPACING for
//     layout(quads, ATOLL_TESS_SPACING, ccw) in;
inline std::string defines(const PolicyData &p) {
    return std::string("#define ATOLL_TESSELLATION 1\n#define ATOLL_TESS_SPACING ") + spacing(p.header.z) + "\n";
}

// Patches of 4 vertices per draw call, so that no call can make the primitive generator emit
// 65536 vertices or more: Mesa's llvmpipe (the CI's GL) indexes a draw's tessellated vertices
// with 16 bits, and past that limit it silently draws garbage or nothing (measured: 8 x 8
// patches at level 40 scrambled, at 64 empty, with GL_PRIMITIVES_GENERATED still right).
// A quad patch at level L emits at most (L + 1)^2 vertices; fractional modes round up by one.
inline uint32_t patches_per_draw(const PolicyData &p) {
    const double level = p.levels.y >= 1.0f && p.levels.y <= 64.0f ? double(p.levels.y) : 64.0;
    const double vertices = (std::ceil(level) + 2.0) * (std::ceil(level) + 2.0);
    return uint32_t(std::max(1.0, std::floor(65535.0 / vertices)));
}

// Draws `patches` quad patches (4 vertices each, from vertex 0) in as many calls as
// patches_per_draw asks; GL_PATCH_VERTICES is set to 4.
inline void draw_patches(const PolicyData &p, uint32_t patches) {
    glPatchParameteri(GL_PATCH_VERTICES, 4);
    const uint32_t step = patches_per_draw(p);
    for (uint32_t first = 0; first < patches; first += step)
        glDrawArrays(GL_PATCHES, GLint(4 * first), GLsizei(4 * std::min(step, patches - first)));
}

// This frame's policy as a surface plugin keeps it between its passes and drawables.
class Policy {
public:
    // Reads "tessellation.policy" when the pass's optional read resolved; false (and absent)
    // when no tessellation plugin offers it. Throws atl::Error naming both versions for a
    // policy of another layout, and the sizes for a buffer that is not one policy.
    bool read(const atl::PassContext &ctx) {
        buffer_ = ctx.buffer(k_resource);
        if (!buffer_) return false;
        GLint64 size = 0;
        glGetNamedBufferParameteri64v(buffer_, GL_BUFFER_SIZE, &size);
        if (size != GLint64(k_bytes)) {
            buffer_ = 0;
            throw atl::Error(std::string(k_resource) + " is " + std::to_string(size) + " bytes, but a policy is " +
                             std::to_string(k_bytes) + "; the tessellation plugin in use was built for another SDK");
        }
        glGetNamedBufferSubData(buffer_, 0, k_bytes, &data_);
        if (data_.header.x != k_layout_version) {
            const uint32_t v = data_.header.x;
            buffer_ = 0;
            throw atl::Error(std::string(k_resource) + " has layout version " + std::to_string(v) +
                             ", but this plugin reads version " + std::to_string(k_layout_version) +
                             "; rebuild it against the SDK of the tessellation plugin in use");
        }
        return true;
    }
    bool present() const { return buffer_ != 0; }
    void clear() { buffer_ = 0; }
    const PolicyData &data() const { return data_; }
    GLuint buffer() const { return buffer_; }
    void bind() const { glBindBufferBase(GL_UNIFORM_BUFFER, k_binding, buffer_); }
    static void unbind() { glBindBufferBase(GL_UNIFORM_BUFFER, k_binding, 0); }

private:
    GLuint buffer_ = 0;
    PolicyData data_{};
};

} // namespace atl::tessellation

#endif // ATOLL_TESSELLATION_HPP

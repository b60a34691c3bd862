// The lighting contract: what a geometry plugin needs to be lit and shadowed by a lighting
// plugin (org.atoll.lighting or any other that offers the same resources), part of the
// installed SDK. See docs/writing-a-plugin.md, "Lit geometry".
//
//   resources  "lights.data"     ATOLL_FORMAT_BUFFER: Header, then Header::count AtollLights, the
//                                Header::shadow_count shadow-casting ones first (light k on layer k)
//              "shadow.maps"     DEPTH32F 2D array, one layer per shadow-casting light
//              "lights.clusters" ATOLL_FORMAT_BUFFER: ClusterHeader, then a bit mask per cell
//                                of the lights past Header::everywhere that reach it; exists
//                                only while the lighting clusters its lights
//   bindings   k_binding, k_cluster_binding (storage buffers), k_binding (uniform buffer: the
//              light list as the shaders read it while it fits a uniform block), k_shadow_unit
//              (texture unit, with a compare sampler)
//   GLSL       atoll/common.glsl, atoll/lighting.glsl, atoll/lights_block.glsl; defines
//              ATOLL_LIGHTS, ATOLL_SHADOWS and ATOLL_CLUSTERS select what is compiled in
//   version    Header::layout_version == k_layout_version, checked by Bindings::bind
//
// A lit pass lists k_optional_reads as optional reads, then each frame (a test compiles this):
//     const atl::lighting::Config f = atl::lighting::features(ctx); // what exists this frame
//     GLuint program = variants.get(f, [&](const std::string &defines) { return build(defines); });
//     bindings.bind(ctx, f);
//     glUseProgram(program); // ... draw ...
//     bindings.unbind();
// Variants are built on first use, so a scene without lights or shadows never compiles them.
// Header-only; GL through the including plugin's own glad. AtollLight comes from
// atoll/lighting.glsl compiled as C++, so the struct the GPU reads and the one the CPU writes
// are one declaration; the asserts pin it to std430's offsets.
#ifndef ATOLL_LIGHTING_HPP
#define ATOLL_LIGHTING_HPP

#include "atoll/glsl.hpp"
#include "atoll/plugin.hpp"

#define ATOLL_FN inline
namespace atl::glsl {
#include "atoll/lighting.glsl"
} // namespace atl::glsl
#undef ATOLL_FN

#include <glad/gl.h>

#include <algorithm>
#include <array>
#include <map>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

namespace atl::lighting {

using Light = glsl::AtollLight;

// Mirrors `AtollLights` in shaders/atoll/lights_block.glsl: a 32-byte header, then the lights,
// the shadow-casting ones first (light k < shadow_count uses layer k of "shadow.maps"), then
// those every lit pixel loops over, then the ones only "lights.clusters" lists.
// 1: two fixed maps named by slot (before entities); 2: no light range, no clusters.
constexpr uint32_t k_layout_version = 3;

struct Header {
    uint32_t count;
    uint32_t shadow_count;
    uint32_t layout_version; // k_layout_version: a reader built for another refuses the buffer
    uint32_t everywhere;     // lights [0, everywhere) reach every pixel; == count unless clustered
    float ambient[4];

    // The buffer is exactly this size, so a lit pass learns the count from the buffer's size
    // (GL_BUFFER_SIZE) without reading the GPU's memory back.
    static constexpr uint32_t bytes_for(uint32_t lights) { return 32u + lights * 160u; }
};

constexpr uint32_t k_binding = 3;         // ATOLL_LIGHTS_BINDING
constexpr uint32_t k_cluster_binding = 5; // ATOLL_CLUSTERS_BINDING
constexpr uint32_t k_shadow_unit = 6;     // ATOLL_SHADOW_UNIT: the depth array "shadow.maps"

// Mirrors `AtollClusters` in shaders/atoll/lights_block.glsl; then dims[0..2] cells of dims[3]
// 32-bit words each, cell x + dims[0] * (y + dims[1] * z) (glsl::cluster_index), bit i of a
// cell = light Header::everywhere + i.
struct ClusterHeader {
    float view_projection[16]; // the camera the cells were built for
    float view_depth[4];       // dot(view_depth, (world, 1)) = distance along the view axis
    float slicing[4];          // near, slices / log2(far / near), 0, 0
    uint32_t dims[4];          // tiles across, tiles up, depth slices, words per cell

    static constexpr uint64_t bytes_for(const uint32_t d[4]) { return 112u + uint64_t(d[0]) * d[1] * d[2] * d[3] * 4u; }
};
static_assert(sizeof(ClusterHeader) == 112);

static_assert(sizeof(Header) == 32);
static_assert(offsetof(Header, ambient) == 16);
static_assert(sizeof(glm::vec4) == 16 && sizeof(glm::mat4) == 64);
static_assert(offsetof(Light, position_type) == 0);
static_assert(offsetof(Light, direction_range) == 16);
static_assert(offsetof(Light, color_intensity) == 32);
static_assert(offsetof(Light, attenuation) == 48);
static_assert(offsetof(Light, cone_shadow) == 64);
static_assert(offsetof(Light, shadow_params) == 80);
static_assert(offsetof(Light, shadow_matrix) == 96);
static_assert(sizeof(Light) == 160, "std430 array stride of AtollLight is 160 bytes");
static_assert(Header::bytes_for(1) == sizeof(Header) + sizeof(Light));

enum Feature : unsigned { k_lights = 1u, k_shadows = 2u, k_clusters = 4u };

inline const std::vector<std::string> k_optional_reads = {"lights.data", "shadow.maps", "lights.clusters"};

// The light a lit plugin shades with when no lighting plugin is loaded: one sun and a sky fill,
// the same in every plugin, so a scene looks alike whichever of them draw it. The direction
// points towards the sun (not normalised: shaders normalise it).
inline constexpr std::array<float, 3> k_default_sun_direction = {0.45f, 0.75f, 0.35f};
inline constexpr std::array<float, 3> k_default_sun_color = {1.0f, 0.95f, 0.85f};
inline constexpr std::array<float, 3> k_default_ambient = {0.22f, 0.26f, 0.32f};

// Up to this many lights the lit shader is compiled for the exact counts (loops with constant
// bounds, nothing for a light type that is absent); above it one generic variant reads the
// counts from the header, so a scene adding lights every frame does not compile every frame.
// ATOLL_LIT_GENERIC=1 in the environment forces the generic variant, to measure what the
// specialisation buys.
constexpr uint32_t k_max_specialized_lights = 16;

// What the lighting offers this frame: which resources, and how many lights of each sort.
struct Config {
    unsigned flags = 0;    // Feature bits
    uint32_t lights = 0;   // in lights.data
    uint32_t shadowed = 0; // the first `shadowed` lights cast, one layer of shadow.maps each
    bool operator<(const Config &o) const {
        return flags != o.flags ? flags < o.flags : lights != o.lights ? lights < o.lights : shadowed < o.shadowed;
    }
};

// Counts come from the objects' sizes (GL state queries, no read-back of GPU memory).
inline Config features(const atl::PassContext &ctx) {
    Config c;
    const GLuint buffer = ctx.buffer("lights.data");
    if (!buffer) return c;
    c.flags = k_lights;
    GLint64 size = 0;
    glGetNamedBufferParameteri64v(buffer, GL_BUFFER_SIZE, &size);
    c.lights = size >= 32 ? uint32_t((size - 32) / 160) : 0;
    if (const GLuint maps = ctx.texture("shadow.maps")) {
        c.flags |= k_shadows;
        GLint layers = 0;
        glGetTextureLevelParameteriv(maps, 0, GL_TEXTURE_DEPTH, &layers);
        c.shadowed = std::min(uint32_t(layers), c.lights);
    }
    if (ctx.buffer("lights.clusters")) c.flags |= k_clusters;
    return c;
}

inline bool specialised(const Config &c) {
    static const bool generic = [] {
        const char *e = std::getenv("ATOLL_LIT_GENERIC");
        return e && *e && std::string(e) != "0";
    }();
    return !generic && (c.flags & k_lights) && !(c.flags & k_clusters) && c.lights <= k_max_specialized_lights;
}

// The size of the uniform block's light array the variant for `c` reads, 0 for the storage
// buffer: the exact count when specialised; otherwise a power of two from 32 up, or the most
// lights GL_MAX_UNIFORM_BLOCK_SIZE holds (409 at 64 KiB), so a scene adding lights recompiles
// only when the count doubles. llvmpipe reads a uniform block once per draw and a storage
// buffer per pixel lane: the lit passes of a four-light scene ran 2.4x as long on the storage
// buffer, of 66 lights 3.9x.
inline uint32_t uniform_capacity(const Config &c) {
    if (!(c.flags & k_lights) || c.lights == 0) return 0;
    if (specialised(c)) return c.lights;
    static const uint64_t most = [] {
        GLint64 bytes = 0;
        glGetInteger64v(GL_MAX_UNIFORM_BLOCK_SIZE, &bytes);
        return bytes > 32 ? uint64_t(bytes - 32) / 160u : 0u;
    }();
    if (c.lights > most) return 0;
    uint64_t cap = 32;
    while (cap < c.lights) cap *= 2;
    return uint32_t(std::min(cap, most));
}

inline std::string defines(const Config &c) {
    std::string d;
    if (c.flags & k_lights) d += "#define ATOLL_LIGHTS 1\n";
    if (c.flags & k_shadows) d += "#define ATOLL_SHADOWS 1\n";
    if (c.flags & k_clusters) d += "#define ATOLL_CLUSTERS 1\n";
    if (specialised(c)) {
        const uint32_t shadowed = c.flags & k_shadows ? c.shadowed : 0;
        d += "#define ATOLL_LIGHT_COUNT " + std::to_string(c.lights) + "u\n#define ATOLL_SHADOW_COUNT " +
             std::to_string(shadowed) + "u\n";
        // F(i) for each light at a constant index: NIR unrolls no loop over a lit body, and a
        // loop counter makes every load from the light list a per-lane gather on llvmpipe.
        auto each = [&](const char *name, uint32_t from, uint32_t to) {
            d += std::string("#define ") + name + "(F)";
            for (uint32_t i = from; i < to; ++i) d += " F(" + std::to_string(i) + "u)";
            d += "\n";
        };
        each("ATOLL_SHADOWED_LIGHTS", 0, shadowed);
        each("ATOLL_UNSHADOWED_LIGHTS", shadowed, c.lights);
    }
    if (const uint32_t cap = uniform_capacity(c)) d += "#define ATOLL_LIGHT_ARRAY " + std::to_string(cap) + "\n";
    return d;
}

// One program per light configuration, built lazily by `build(defines)` and kept.
class Variants {
public:
    template <class Build>
    GLuint get(const Config &c, Build &&build) {
        Config key = c;
        if (!specialised(key)) key.lights = UINT32_MAX, key.shadowed = uniform_capacity(c); // generic, per capacity
        GLuint &p = programs_[key];
        if (!p) p = build(defines(c));
        return p;
    }
    ~Variants() {
        for (const auto &[_, p] : programs_) glDeleteProgram(p);
    }

private:
    std::map<Config, GLuint> programs_;
};

// Binds lights.data at its fixed binding and the shadow maps' depth array, with a depth-compare
// sampler, at its fixed unit (shaders/atoll/lights_block.glsl); unbinds what it bound.
class Bindings {
public:
    // Throws atl::Error naming both versions when the light list has a layout this plugin was
    // not built for (checked when the buffer first appears: it is re-created, never re-laid).
    void bind(const atl::PassContext &ctx, const Config &c) {
        if (c.flags & k_lights) {
            const GLuint buffer = ctx.buffer("lights.data");
            if (buffer != checked_) {
                Header head{};
                glGetNamedBufferSubData(buffer, 0, sizeof head, &head);
                if (head.layout_version != k_layout_version)
                    throw atl::Error("lights.data has light-list layout version " +
                                     std::to_string(head.layout_version) + ", but this plugin reads version " +
                                     std::to_string(k_layout_version) +
                                     "; rebuild it against the SDK of the lighting plugin in use");
                checked_ = buffer;
            }
            glBindBufferBase(GL_SHADER_STORAGE_BUFFER, k_binding, buffer);
            bind_uniform(buffer, c);
        }
        if (c.flags & k_clusters)
            glBindBufferBase(GL_SHADER_STORAGE_BUFFER, k_cluster_binding, ctx.buffer("lights.clusters"));
        if (!(c.flags & k_shadows)) return;
        if (!sampler_) {
            glCreateSamplers(1, &sampler_);
            glSamplerParameteri(sampler_, GL_TEXTURE_MIN_FILTER, GL_LINEAR); // 2x2 hardware PCF per tap
            glSamplerParameteri(sampler_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
            glSamplerParameteri(sampler_, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
            glSamplerParameteri(sampler_, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
            glSamplerParameteri(sampler_, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
            glSamplerParameteri(sampler_, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
        }
        glBindTextureUnit(k_shadow_unit, ctx.texture("shadow.maps"));
        glBindSampler(k_shadow_unit, sampler_);
    }
    void unbind() {
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, k_binding, 0);
        glBindBufferBase(GL_UNIFORM_BUFFER, k_binding, 0);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, k_cluster_binding, 0);
        glBindTextureUnit(k_shadow_unit, 0);
        glBindSampler(k_shadow_unit, 0);
    }
    ~Bindings() {
        glDeleteSamplers(1, &sampler_);
        glDeleteBuffers(1, &uniform_);
    }

private:
    // The specialised variants' block is the buffer itself (exactly its size); a generic one's
    // is larger than the list, so the list is copied, on the GPU, into a buffer of the block's
    // size.
    void bind_uniform(GLuint buffer, const Config &c) {
        const uint32_t cap = uniform_capacity(c);
        if (!cap) return;
        if (specialised(c)) {
            glBindBufferBase(GL_UNIFORM_BUFFER, k_binding, buffer);
            return;
        }
        if (cap != uniform_capacity_) {
            glDeleteBuffers(1, &uniform_);
            glCreateBuffers(1, &uniform_);
            glNamedBufferStorage(uniform_, GLsizeiptr(Header::bytes_for(cap)), nullptr, 0);
            uniform_capacity_ = cap;
        }
        glCopyNamedBufferSubData(buffer, uniform_, 0, 0, GLsizeiptr(Header::bytes_for(c.lights)));
        glBindBufferBase(GL_UNIFORM_BUFFER, k_binding, uniform_);
    }

    GLuint sampler_ = 0;
    GLuint uniform_ = 0;            // the generic variants' block
    uint32_t uniform_capacity_ = 0; // its light array's size
    GLuint checked_ = 0;            // the light buffer whose layout version was checked
};

} // namespace atl::lighting

#endif // ATOLL_LIGHTING_HPP

// The light list's memory layout, shared by the lighting plugin (which fills it), geometry
// plugins (which bind it) and tests. AtollLight itself comes from shaders/atoll/lighting.glsl
// compiled as C++, so the struct the GPU reads and the one the CPU writes are one declaration;
// the asserts below pin it to std430's offsets (every member a vec4 or mat4: 16-byte aligned).
#pragma once

#include "core/shader/glsl_cpp.hpp"

#define ATOLL_FN inline
namespace atl::glsl {
#include "shaders/atoll/lighting.glsl"
} // namespace atl::glsl
#undef ATOLL_FN

#include <cstddef>
#include <cstdint>

namespace atl::lighting {

using Light = glsl::AtollLight;

// Mirrors `AtollLights` in shaders/atoll/lights_block.glsl: a 32-byte header, then the lights,
// the shadow-casting ones first (light k < shadow_count uses layer k of "shadow.maps").
constexpr uint32_t k_layout_version = 2; // 1: two fixed maps named by slot (before entities)

struct Header {
    uint32_t count;
    uint32_t shadow_count;
    uint32_t layout_version; // k_layout_version: a reader built for another refuses the buffer
    uint32_t reserved;
    float ambient[4];

    static constexpr uint32_t bytes_for(uint32_t lights) {
        return 32u + (lights > 0 ? lights : 1u) * 160u;
    }
};

constexpr uint32_t k_binding = 3;      // ATOLL_LIGHTS_BINDING
constexpr uint32_t k_shadow_unit = 6;  // ATOLL_SHADOW_UNIT: the depth array "shadow.maps"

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

} // namespace atl::lighting

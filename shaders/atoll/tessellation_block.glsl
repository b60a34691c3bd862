// The tessellation plugin's policy as a tessellation control shader sees it. GLSL only (it
// declares a uniform block). Include after atoll/common.glsl and atoll/tessellation.glsl. The
// block is the buffer "tessellation.policy" bound with glBindBufferBase(GL_UNIFORM_BUFFER,
// ATOLL_TESSELLATION_BINDING, ...) (atl::tessellation::Policy::bind in
// sdk/include/atoll/tessellation.hpp); the numbers mirror that header (layout version 1).
#ifndef ATOLL_TESSELLATION_BLOCK_GLSL
#define ATOLL_TESSELLATION_BLOCK_GLSL

#define ATOLL_TESSELLATION_BINDING 4

layout(std140, binding = ATOLL_TESSELLATION_BINDING) uniform AtollTessellationBlock {
    AtollTessellationPolicy atoll_tess_policy;
};

#endif // ATOLL_TESSELLATION_BLOCK_GLSL

// Compiles the shared GLSL math (shaders/atoll/*.glsl) as C++ on top of GLM, so the exact code
// the GPU runs can be unit-tested and reused on the CPU. The subset rules the .glsl files follow
// are documented at the top of shaders/atoll/common.glsl.
#pragma once

#include <glm/glm.hpp>

// Header-defined functions need inline linkage in C++; GLSL has no such keyword.
#define ATOLL_FN inline

namespace atl::glsl {
using namespace glm;

#include "shaders/atoll/common.glsl"

} // namespace atl::glsl

#undef ATOLL_FN

// Compiles the shared GLSL library (atoll/*.glsl, installed beside this header) as C++ on top of
// GLM, so the exact code the GPU runs can be unit-tested and reused on the CPU. The subset rules
// the .glsl files follow are documented at the top of atoll/common.glsl. Another file of the
// library is compiled the same way:
//     #define ATOLL_FN inline
//     namespace atl::glsl {
//     #include "atoll/heightfield.glsl"
//     }
//     #undef ATOLL_FN
#ifndef ATOLL_GLSL_HPP
#define ATOLL_GLSL_HPP

#include <glm/glm.hpp>

// Header-defined functions need inline linkage in C++; GLSL has no such keyword.
#define ATOLL_FN inline

namespace atl::glsl {
using namespace glm;

#include "atoll/common.glsl"

} // namespace atl::glsl

#undef ATOLL_FN

#endif // ATOLL_GLSL_HPP

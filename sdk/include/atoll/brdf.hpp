// The physically based BRDF of the lighting contract (atoll/brdf.glsl: GGX distribution,
// height-correlated Smith visibility, Schlick Fresnel, Lambert diffuse, metallic-roughness
// materials) compiled as C++ on GLM, so CPU code and tests evaluate exactly what the GPU runs.
// Header-only, no GL. A lit shader chooses it with atoll_shade_brdf (atoll/lights_block.glsl)
// in place of atoll_shade; see docs/writing-a-plugin.md, "Lit geometry".
#ifndef ATOLL_BRDF_HPP
#define ATOLL_BRDF_HPP

#include "atoll/glsl.hpp"

#define ATOLL_FN inline
namespace atl::glsl {
#include "atoll/lighting.glsl"
#include "atoll/brdf.glsl"
} // namespace atl::glsl
#undef ATOLL_FN

namespace atl::brdf {
using Material = glsl::AtollMaterial;
using glsl::atoll_material;
using glsl::brdf_ambient;
using glsl::brdf_ambient_specular;
using glsl::brdf_diffuse_color;
using glsl::brdf_diffuse_lambert;
using glsl::brdf_distribution_ggx;
using glsl::brdf_evaluate;
using glsl::brdf_f0;
using glsl::brdf_fresnel_schlick;
using glsl::brdf_light_contribution;
using glsl::brdf_visibility_smith_ggx;
} // namespace atl::brdf

#endif // ATOLL_BRDF_HPP

// GGX importance sampling for the environment's prefilter and split-sum table (the sky's own
// code; compiled as C++ by the sky's tests). Subset rules at the top of atoll/common.glsl.
#ifndef SKY_PREFILTER_MATH_GLSL
#define SKY_PREFILTER_MATH_GLSL

// Needs atoll/common.glsl and atoll/environment.glsl included first.

// Van der Corput radical inverse in base 2: the second coordinate of the Hammersley set.
ATOLL_FN float radical_inverse(uint bits)
{
    uint b = (bits << 16u) | (bits >> 16u);
    b = ((b & 0x55555555u) << 1u) | ((b & 0xAAAAAAAAu) >> 1u);
    b = ((b & 0x33333333u) << 2u) | ((b & 0xCCCCCCCCu) >> 2u);
    b = ((b & 0x0F0F0F0Fu) << 4u) | ((b & 0xF0F0F0F0u) >> 4u);
    b = ((b & 0x00FF00FFu) << 8u) | ((b & 0xFF00FF00u) >> 8u);
    return float(b) * 2.3283064365386963e-10f;
}

// A GGX-distributed half vector around +z for the point xi in [0, 1)^2; alpha = roughness^2.
ATOLL_FN vec3 ggx_half_vector(vec2 xi, float alpha)
{
    float phi = 2.0f * ATOLL_PI * xi.x;
    float a2 = alpha * alpha;
    float cos_theta = sqrt((1.0f - xi.y) / (1.0f + (a2 - 1.0f) * xi.y));
    float sin_theta = sqrt(max(1.0f - cos_theta * cos_theta, 0.0f));
    return vec3(sin_theta * cos(phi), sin_theta * sin(phi), cos_theta);
}

// GGX normal distribution D(h) at n.h.
ATOLL_FN float ggx_distribution(float n_dot_h, float alpha)
{
    float a2 = alpha * alpha;
    float d = n_dot_h * n_dot_h * (a2 - 1.0f) + 1.0f;
    return a2 / max(ATOLL_PI * d * d, 1e-30f);
}

// Height-correlated Smith visibility G / (4 n.l n.v) (Heitz 2014, as in Filament).
ATOLL_FN float smith_ggx_visibility(float n_dot_v, float n_dot_l, float alpha)
{
    float a2 = alpha * alpha;
    float gv = n_dot_l * sqrt(n_dot_v * n_dot_v * (1.0f - a2) + a2);
    float gl = n_dot_v * sqrt(n_dot_l * n_dot_l * (1.0f - a2) + a2);
    return 0.5f / max(gv + gl, 1e-30f);
}

// The split sum's (A, B) at n.v and perceptual roughness from `samples` GGX samples (Karis
// 2013): F0 * A + B is the specular albedo with Schlick's Fresnel.
ATOLL_FN vec2 split_sum_dfg(float n_dot_v, float roughness, uint samples)
{
    float nv = clamp(n_dot_v, 1e-4f, 1.0f);
    float alpha = roughness * roughness;
    vec3 v = vec3(sqrt(1.0f - nv * nv), 0.0f, nv);
    vec2 ab = vec2(0.0f);
    for (uint i = 0u; i < samples; ++i) {
        vec2 xi = vec2((float(i) + 0.5f) / float(samples), radical_inverse(i));
        vec3 h = ggx_half_vector(xi, alpha);
        float v_dot_h = dot(v, h);
        vec3 l = h * (2.0f * v_dot_h) - v;
        if (l.z > 0.0f && v_dot_h > 0.0f) {
            float g = smith_ggx_visibility(nv, l.z, alpha) * l.z * (4.0f * v_dot_h / h.z);
            float c = 1.0f - v_dot_h;
            float fc = c * c * c * c * c;
            ab += vec2(1.0f - fc, fc) * g;
        }
    }
    return ab / float(max(samples, 1u));
}

#endif // SKY_PREFILTER_MATH_GLSL

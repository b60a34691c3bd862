#version 450 core
// One tile of the water grid, (u_tile.w + 1)^2 vertices from gl_VertexID (no vertex buffer),
// displaced by the model the defines select: WATER_GERSTNER (a sum of Gerstner waves) or the
// seed's blend of two heightmaps; WATER_FINITE_DIFFERENCES replaces the analytic normal with
// the seed's differences over the grid spacing, to compare the two.
#include "atoll/common.glsl"
#include "water_math.glsl"

layout(std430, binding = 4) readonly buffer WaterWaves {
    vec4 water_waves[]; // Gerstner: two per wave; blend: the two heightmaps' cosines, one each
};
uniform mat4 u_view_projection;
uniform vec4 u_tile;        // x0, z0, cell size, cells per side
uniform float u_level;      // rest height of the surface
uniform int u_wave_count;   // Gerstner waves, or cosines per heightmap
uniform float u_blend_t;    // blend: 0 first heightmap .. 1 second
uniform vec3 u_amplitude;   // blend: min factor, max - min, 1 / lattice cell
uniform uint u_seed;        // blend: of the random amplitudes
uniform float u_fd_spacing; // finite differences: the grid spacing
out vec3 v_world;
out vec3 v_normal;

#ifdef WATER_GERSTNER
vec3 surface_point(vec2 p)
{
    vec3 q = vec3(p.x, 0.0, p.y);
    for (int i = 0; i < u_wave_count; ++i) q += gerstner_offset(p, water_waves[2 * i], water_waves[2 * i + 1]);
    return q;
}
vec3 analytic_normal(vec2 p)
{
    vec3 dx = vec3(1.0, 0.0, 0.0), dz = vec3(0.0, 0.0, 1.0);
    for (int i = 0; i < u_wave_count; ++i) {
        dx += gerstner_dpdx(p, water_waves[2 * i], water_waves[2 * i + 1]);
        dz += gerstner_dpdz(p, water_waves[2 * i], water_waves[2 * i + 1]);
    }
    return surface_normal(dx, dz);
}
#else
// (h, dh/dx, dh/dz) of the blended, amplitude-scaled height field.
vec3 blend_field(vec2 p)
{
    vec3 m0 = vec3(0.0), m1 = vec3(0.0);
    for (int i = 0; i < u_wave_count; ++i) {
        m0 += cosine_term(p, water_waves[i]);
        m1 += cosine_term(p, water_waves[u_wave_count + i]);
    }
    vec3 g = lattice_noise(p * u_amplitude.z, u_seed);
    vec3 a = vec3(u_amplitude.x + u_amplitude.y * g.x, u_amplitude.y * u_amplitude.z * g.y,
                  u_amplitude.y * u_amplitude.z * g.z);
    return blend_height(m0, m1, u_blend_t, a);
}
vec3 surface_point(vec2 p) { return vec3(p.x, blend_field(p).x, p.y); }
vec3 analytic_normal(vec2 p) { return height_normal(blend_field(p)); }
#endif

void main()
{
    int side = int(u_tile.w) + 1;
    vec2 p = u_tile.xy + vec2(gl_VertexID % side, gl_VertexID / side) * u_tile.z;
    vec3 q = surface_point(p);
#ifdef WATER_FINITE_DIFFERENCES
    float d = u_fd_spacing;
    vec3 l = surface_point(p - vec2(d, 0.0)), r = surface_point(p + vec2(d, 0.0));
    vec3 b = surface_point(p - vec2(0.0, d)), f = surface_point(p + vec2(0.0, d));
#ifdef WATER_GERSTNER
    v_normal = surface_normal(r - l, f - b);
#else
    v_normal = height_normal_fd(l.y, r.y, b.y, f.y, d);
#endif
#else
    v_normal = analytic_normal(p);
#endif
    v_world = vec3(q.x, u_level + q.y, q.z);
    gl_Position = u_view_projection * vec4(v_world, 1.0);
}

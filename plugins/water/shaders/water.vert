#version 450 core
// One tile of the water grid, (c + 1)^2 vertices from gl_VertexID (no vertex buffer), c =
// u_tile.w cells per side at this tile's level of detail, displaced by the model the defines
// select: WATER_GERSTNER (a sum of Gerstner waves) or the reference scene's blend of two heightmaps;
// WATER_FINITE_DIFFERENCES replaces the analytic normal with the reference scene's differences over the
// tile's grid spacing, to compare the two. Positions come from integer coordinates on the finest
// grid, so a vertex shared by two tiles is computed from the same numbers in both; on an edge
// next to a coarser tile the vertices between the coarse ones collapse onto them (u_stitch), so
// the two tiles meet without cracks.
#include "atoll/common.glsl"
#include "water_math.glsl"
#if defined(WATER_VERTEX_SHADOWS) || defined(WATER_VERTEX_LIGHTS)
// Per vertex instead of per fragment, interpolated, in the specialised light configurations
// only (the varyings' sizes are the counts): the PCF taps of each shadow-casting light
// (shadow_stage vertex, ATOLL_SHADOW_COUNT >= 1), and each light's direction and falloff
// (light_stage vertex, ATOLL_LIGHT_COUNT >= 1).
#include "atoll/lighting.glsl"
#include "atoll/lights_block.glsl"
#endif
#ifdef WATER_VERTEX_SHADOWS
out float v_shadow[ATOLL_SHADOW_COUNT];
#endif
#ifdef WATER_VERTEX_LIGHTS
out vec4 v_light[ATOLL_LIGHT_COUNT];
#endif

// Gerstner: two vec4 per wave; blend: the two heightmaps' cosines, one each. A set of up to
// k_max_uniform_waves waves is compiled in (WATER_WAVE_COUNT): a uniform array read at constant
// indices, which llvmpipe loads once per draw where it fetches a storage buffer per vertex.
#ifdef WATER_WAVE_COUNT
uniform vec4 water_waves[WATER_WAVE_VEC4S];
#define WAVE_COUNT WATER_WAVE_COUNT
#else
layout(std430, binding = 4) readonly buffer WaterWaves {
    vec4 water_waves[];
};
#define WAVE_COUNT u_wave_count
#endif
uniform mat4 u_view_projection;
uniform ivec4 u_tile;       // x0, z0 in finest cells; finest cells per cell of this tile; cells per side
uniform vec3 u_grid;        // x, z of the grid's corner; size of a finest cell
uniform ivec4 u_stitch;     // -x, +x, -z, +z edges: this tile's cells per neighbour's cell (1: none)
uniform float u_level;      // rest height of the surface
uniform int u_wave_count;   // Gerstner waves, or cosines per heightmap (without WATER_WAVE_COUNT)
uniform float u_blend_t;    // blend: 0 first heightmap .. 1 second
uniform vec3 u_amplitude;   // blend: min factor, max - min, 1 / lattice cell
uniform uint u_seed;        // blend: of the random amplitudes
uniform float u_fd_spacing; // finite differences: the grid spacing
uniform vec4 u_lod;         // eye x, y, z; lod_distance (0: none)
out vec3 v_world;
out vec3 v_normal;

// The spacing the level of detail gives the rest point p (0 without levels of detail).
float spacing_at(vec2 p)
{
    return lod_spacing(length(vec3(p.x, u_level, p.y) - u_lod.xyz), u_grid.z, u_lod.w);
}

#ifdef WATER_GERSTNER
vec4 faded(vec4 a, float spacing) { return vec4(a.xyz, a.w * wave_fade(a.z, spacing)); }
vec3 surface_point(vec2 p)
{
    vec3 q = vec3(p.x, 0.0, p.y);
    float s = spacing_at(p);
    for (int i = 0; i < WAVE_COUNT; ++i) q += gerstner_offset(p, faded(water_waves[2 * i], s), water_waves[2 * i + 1]);
    return q;
}
// Exact for the faded waves, whose fade varies slowly enough with p to leave out of it.
vec3 analytic_normal(vec2 p)
{
    vec3 dx = vec3(1.0, 0.0, 0.0), dz = vec3(0.0, 0.0, 1.0);
    float s = spacing_at(p);
    for (int i = 0; i < WAVE_COUNT; ++i) {
        vec4 a = faded(water_waves[2 * i], s);
        dx += gerstner_dpdx(p, a, water_waves[2 * i + 1]);
        dz += gerstner_dpdz(p, a, water_waves[2 * i + 1]);
    }
    return surface_normal(dx, dz);
}
#else
// (h, dh/dx, dh/dz) of the blended, amplitude-scaled height field.
vec3 blend_field(vec2 p)
{
    vec3 m0 = vec3(0.0), m1 = vec3(0.0);
    float s = spacing_at(p);
    for (int i = 0; i < WAVE_COUNT; ++i) {
        vec4 c0 = water_waves[i], c1 = water_waves[WAVE_COUNT + i];
        c0.z *= wave_fade(length(c0.xy), s);
        c1.z *= wave_fade(length(c1.xy), s);
        m0 += cosine_term(p, c0);
        m1 += cosine_term(p, c1);
    }
    vec3 g = lattice_noise(p * u_amplitude.z, u_seed);
    vec3 a = vec3(u_amplitude.x + u_amplitude.y * g.x, u_amplitude.y * u_amplitude.z * g.y,
                  u_amplitude.y * u_amplitude.z * g.z);
    return blend_height(m0, m1, u_blend_t, a);
}
vec3 surface_point(vec2 p) { return vec3(p.x, blend_field(p).x, p.y); }
vec3 analytic_normal(vec2 p) { return height_normal(blend_field(p)); }
#endif

vec2 grid_point(ivec2 local)
{
    return u_grid.xy + vec2(u_tile.xy + local * u_tile.z) * u_grid.z;
}

vec3 vertex_normal(vec2 p)
{
#ifdef WATER_FINITE_DIFFERENCES
    float d = u_fd_spacing;
    vec3 l = surface_point(p - vec2(d, 0.0)), r = surface_point(p + vec2(d, 0.0));
    vec3 b = surface_point(p - vec2(0.0, d)), f = surface_point(p + vec2(0.0, d));
#ifdef WATER_GERSTNER
    return surface_normal(r - l, f - b);
#else
    return height_normal_fd(l.y, r.y, b.y, f.y, d);
#endif
#else
    return analytic_normal(p);
#endif
}

void main()
{
    int c = u_tile.w;
    ivec2 local = ivec2(gl_VertexID % (c + 1), gl_VertexID / (c + 1));
    // The edge this vertex lies on next to a coarser tile, if any: its index along the edge,
    // the step of the coarse vertices, and the direction in which the edge runs.
    int ratio = 1, along = 0;
    ivec2 axis = ivec2(0);
    if (local.x == 0 && u_stitch.x > 1) ratio = u_stitch.x, along = local.y, axis = ivec2(0, 1);
    else if (local.x == c && u_stitch.y > 1) ratio = u_stitch.y, along = local.y, axis = ivec2(0, 1);
    else if (local.y == 0 && u_stitch.z > 1) ratio = u_stitch.z, along = local.x, axis = ivec2(1, 0);
    else if (local.y == c && u_stitch.w > 1) ratio = u_stitch.w, along = local.x, axis = ivec2(1, 0);
    // A vertex between two coarse ones moves onto the one before it: its triangles collapse or
    // fan out from there, so this edge is made of the coarse tile's own vertices, computed from
    // the same numbers. (Placing it on the coarse segment instead leaves T-junctions, which
    // rasterise with pinholes.)
    local -= axis * (along % ratio);
    vec2 p = grid_point(local);
    vec3 q = surface_point(p), n = vertex_normal(p);
    v_normal = n;
    v_world = vec3(q.x, u_level + q.y, q.z);
#ifdef WATER_VERTEX_SHADOWS
#define WATER_VERTEX_SHADOW_(i) v_shadow[i] = atoll_shadow_pcf(atoll_lights[i], v_world, n);
    ATOLL_SHADOWED_LIGHTS(WATER_VERTEX_SHADOW_)
#endif
#ifdef WATER_VERTEX_LIGHTS
#define WATER_VERTEX_LIGHT_(i) v_light[i] = light_incidence(atoll_lights[i], v_world);
    ATOLL_SHADOWED_LIGHTS(WATER_VERTEX_LIGHT_)
    ATOLL_UNSHADOWED_LIGHTS(WATER_VERTEX_LIGHT_)
#endif
    gl_Position = u_view_projection * vec4(v_world, 1.0);
}

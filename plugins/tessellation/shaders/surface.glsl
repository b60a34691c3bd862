// The plugin's surface: a square of u_size centred at u_center, u_patches patches a side,
// displaced by bumps of u_bump.x height and u_bump.y waves across (0 height: the reference scene's flat
// quad). Shared by the vertex, evaluation and fragment stages so the corners the control
// stage measures are the points the evaluation stage produces.
uniform int u_patches;
uniform float u_size;
uniform vec3 u_center;
uniform vec2 u_bump;

const float k_two_pi = 6.28318530718;

// Grid coordinate g in [0, u_patches]^2 -> world position.
vec3 surface_position(vec2 g) {
    vec2 uv = g / float(u_patches);
    float h = u_bump.x * sin(k_two_pi * u_bump.y * uv.x) * sin(k_two_pi * u_bump.y * uv.y);
    return u_center + vec3((uv.x - 0.5) * u_size, h, (uv.y - 0.5) * u_size);
}

// The exact normal of the displaced surface (not of the tessellated triangles), so the
// shading does not depend on the level and the error measures geometry.
vec3 surface_normal(vec2 g) {
    vec2 uv = g / float(u_patches);
    float w = k_two_pi * u_bump.y;
    float size = max(u_size, 1e-30);
    float dx = u_bump.x * w * cos(w * uv.x) * sin(w * uv.y) / size;
    float dz = u_bump.x * w * sin(w * uv.x) * cos(w * uv.y) / size;
    return normalize(vec3(-dx, 1.0, -dz));
}

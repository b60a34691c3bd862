#version 450 core
// (angle around the ring, angle around the tube) to a point of the torus and its exact normal.
layout(location = 0) in vec2 a_angles;
uniform mat4 u_view_projection;
uniform mat4 u_model;
uniform vec2 u_radii; // major, minor
out vec3 v_world;
out vec3 v_normal;

void main() {
    vec3 ring = vec3(cos(a_angles.x), 0.0, sin(a_angles.x));
    vec3 n = cos(a_angles.y) * ring + vec3(0.0, sin(a_angles.y), 0.0);
    vec4 w = u_model * vec4(u_radii.x * ring + u_radii.y * n, 1.0);
    v_world = w.xyz;
    v_normal = mat3(u_model) * n; // a rotation and a translation: no inverse transpose needed
    gl_Position = u_view_projection * w;
}

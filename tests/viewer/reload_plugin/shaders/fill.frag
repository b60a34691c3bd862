#version 450 core
// The shader hot-reload test rewrites TINT.
const vec3 TINT = vec3(1.0);
uniform vec3 u_color;
out vec4 o_color;
void main() { o_color = vec4(u_color * TINT, 1.0); }

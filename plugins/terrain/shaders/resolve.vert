#version 450 core
// One triangle over the viewport at the far plane: with depth test GL_GREATER it reaches only
// pixels some surface drew (depth < 1), so the sky's pixels cost no shading.
void main() {
    vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    gl_Position = vec4(p * 2.0 - 1.0, 1.0, 1.0);
}

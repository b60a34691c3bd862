#version 450 core
// Depth-only phase (shadow maps): alpha-masked texels cast no shadow.
in vec2 v_uv;
in vec4 v_color;
uniform vec4 u_base_color;
uniform sampler2D u_base_texture;
uniform int u_has_texture;
uniform float u_cutoff;

void main() {
    if (u_cutoff >= 0.0) {
        float a = u_base_color.a * v_color.a;
        if (u_has_texture != 0) a *= texture(u_base_texture, v_uv).a;
        if (a < u_cutoff) discard;
    }
}

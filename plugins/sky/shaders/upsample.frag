#version 450 core
// Bilinear upsampling of the low-resolution sky: pixel centres of both sizes map to the same
// uv, so the result is centred and clamp-to-edge repeats the border texels.
layout(binding = 0) uniform sampler2D u_source;
uniform vec2 u_viewport;

layout(location = 0) out vec4 o_color;

void main() {
    o_color = texture(u_source, gl_FragCoord.xy / u_viewport);
}

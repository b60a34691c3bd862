#version 450 core
#include "atoll/common.glsl"
out vec4 color;
void main() {
    AtollLight light;
    light.color_intensity = vec4(1.0, 0.5, 0.25, 1.0);
    color = vec4(light.color_intensity.rgb, 1.0);
}

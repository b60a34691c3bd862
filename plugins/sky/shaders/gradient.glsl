// The sky's gradient for a view direction: atoll/common.glsl's sky_gradient above the horizon;
// below it the fade to the ground colour takes u_ground_fade (sky_gradient's fixed 4 by default,
// so the result is the same to the bit) per unit of -y, so that a scene whose geometry ends
// short of the horizon (a finite sea) can match the ground colour to it a few degrees down.
#ifndef SKY_GRADIENT_GLSL
#define SKY_GRADIENT_GLSL

uniform vec3 u_zenith;
uniform vec3 u_horizon;
uniform vec3 u_ground;
uniform float u_sharpness;
uniform float u_ground_fade;

#ifdef SKY_IMAGE
// An equirectangular environment map replaces the gradient: longitude 0 looks down -z and
// grows towards +x; the image's top row is straight up. Level 0 only: the longitude's seam would
// make a mip lookup pick a blurred level.
layout(binding = 5) uniform sampler2D u_sky_image;

vec3 sky_base(vec3 dir)
{
    vec3 d = safe_normalize(dir, vec3(0.0, 0.0, 1.0));
    float u = atan(d.x, -d.z) / (2.0 * 3.14159265) + 0.5;
    float v = acos(clamp(d.y, -1.0, 1.0)) / 3.14159265;
    return textureLod(u_sky_image, vec2(u, v), 0.0).rgb;
}
#else
vec3 sky_base(vec3 dir)
{
    if (!(dir.y < 0.0)) return sky_gradient(dir, u_horizon, u_zenith, u_ground, u_sharpness);
    vec3 d = safe_normalize(dir, vec3(0.0, 0.0, 1.0));
    return mix(u_horizon, u_ground, saturate(-d.y * u_ground_fade));
}
#endif

#endif // SKY_GRADIENT_GLSL

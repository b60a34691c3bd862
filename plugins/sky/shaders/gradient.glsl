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

vec3 sky_base(vec3 dir)
{
    if (!(dir.y < 0.0)) return sky_gradient(dir, u_horizon, u_zenith, u_ground, u_sharpness);
    vec3 d = safe_normalize(dir, vec3(0.0, 0.0, 1.0));
    return mix(u_horizon, u_ground, saturate(-d.y * u_ground_fade));
}

#endif // SKY_GRADIENT_GLSL

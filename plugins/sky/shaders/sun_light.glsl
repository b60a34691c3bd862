// The sun's light in the sky, for a view direction: a disc of angular radius acos(u_sun_shape.x)
// with an antialiased rim down to acos(u_sun_shape.y), u_sun_disc times the light's
// colour * intensity, setting behind the horizon; and a glow around it, u_sun_shape.z *
// radiance * cos^u_sun_shape.w, which the haze also uses (it is scattered light, the disc is not).
// Both together are capped at 64 per channel.
// The sun comes from the vertex stage (fullscreen.vert, sky_find_sun).
#ifndef SKY_SUN_LIGHT_GLSL
#define SKY_SUN_LIGHT_GLSL

flat in vec3 v_to_sun;
flat in vec3 v_sun_radiance;
uniform vec4 u_sun_shape; // cos(disc radius), cos(disc radius + rim), glow strength, glow sharpness
uniform float u_sun_disc;

vec3 sky_sun(vec3 d, bool disc)
{
    float c = dot(d, v_to_sun);
    vec3 light = v_sun_radiance * (u_sun_shape.z * pow(saturate(c), u_sun_shape.w));
    if (disc) {
        float in_disc = u_sun_shape.x < 1.0 ? smoothstep(u_sun_shape.y, u_sun_shape.x, c) : 0.0;
        light += v_sun_radiance * (u_sun_disc * in_disc * smoothstep(-0.004, 0.004, d.y));
    }
    // At most 64 per channel, like a light's colour * intensity, so that times the exposure (64)
    // stays far inside RGBA16F: the sky's bound grows from 64 * 64 to (64 + 64) * 64.
    return min(light, vec3(64.0));
}

#endif // SKY_SUN_LIGHT_GLSL

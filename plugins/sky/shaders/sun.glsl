// The sky's sun, from the lighting contract's light list (atoll/lights_block.glsl under
// ATOLL_LIGHTS): needs atoll/common.glsl, atoll/lighting.glsl and atoll/lights_block.glsl first.
#ifndef SKY_SUN_GLSL
#define SKY_SUN_GLSL

// The brightest directional light (by luminance of colour * intensity; the first of equals). Not
// the first in the list: the list puts shadow-casting lights first, so its order is not the
// scene's, and a scene's fill light is often a directional light too. Meant for the vertex
// stage (three invocations a pass, whatever the number of lights). radiance is 0 when the list
// has no directional light; a zero direction is "straight down", as for the lit surfaces.
void sky_find_sun(out vec3 to_sun, out vec3 radiance)
{
    to_sun = vec3(0.0, 1.0, 0.0);
    radiance = vec3(0.0);
    float best = 0.0;
    uint count = min(atoll_light_header.x, uint(atoll_lights.length()));
    for (uint i = 0u; i < count; ++i) {
        if (atoll_lights[i].position_type.w != ATOLL_LIGHT_DIRECTIONAL) continue;
        vec3 r = atoll_lights[i].color_intensity.rgb * atoll_lights[i].color_intensity.w;
        float y = dot(r, vec3(0.2126, 0.7152, 0.0722));
        if (y > best) {
            best = y;
            radiance = r;
            to_sun = -safe_normalize(atoll_lights[i].direction_range.xyz, vec3(0.0, -1.0, 0.0));
        }
    }
}

#endif // SKY_SUN_GLSL

// A blended surface's view of the opaque scene: the opaque depth at this pixel (a copy of
// "scene.depth", which the pass is also depth-tested against by GL: atoll/depth_tested.hpp),
// and eye-space distances for fades by the thickness of what lies between. GLSL only; GL
// perspective ([-1, 1] clip depth).
#ifndef OPAQUE_DEPTH_GLSL
#define OPAQUE_DEPTH_GLSL

// Eye-space distance of a window depth (0 near plane, 1 far plane).
float opaque_linear_depth(float window_z, float near_plane, float far_plane)
{
    float z = 2.0 * clamp(window_z, 0.0, 1.0) - 1.0;
    float denom = far_plane + near_plane - z * (far_plane - near_plane);
    return denom > 0.0 ? 2.0 * near_plane * far_plane / denom : far_plane;
}

// The opaque depth under this fragment, which the depth test (GL_LESS) has already found to be
// behind it.
float opaque_depth_at(sampler2D opaque_depth)
{
    return texelFetch(opaque_depth, ivec2(gl_FragCoord.xy), 0).r;
}

// Eye-space thickness between this fragment and the opaque surface behind it (>= 0).
float opaque_thickness(float opaque_window_z, float near_plane, float far_plane)
{
    return max(opaque_linear_depth(opaque_window_z, near_plane, far_plane) -
                   opaque_linear_depth(gl_FragCoord.z, near_plane, far_plane), 0.0);
}

#endif // OPAQUE_DEPTH_GLSL

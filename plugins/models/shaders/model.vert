#version 450 core
// Vertices arrive posed (skinned on the CPU); a_model, per instance, places the node and the
// entity: the entities sharing a file draw each primitive in one instanced call.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec2 a_uv1;
layout(location = 4) in vec4 a_color;
layout(location = 5) in vec4 a_tangent; // xyz, bitangent sign in w; 0 without a normal map
layout(location = 6) in mat4 a_model;          // per instance (locations 6-9)
layout(location = 10) in mat3 a_normal_matrix; // per instance (locations 10-12)
uniform mat4 u_view_projection;
uniform int u_uv_set;         // the TEXCOORD_n the base colour texture reads
uniform mat3 u_uv_transform;  // KHR_texture_transform
out vec3 v_world;
out vec3 v_normal;
out vec2 v_uv;
out vec2 v_uv0;
out vec2 v_uv1;
out vec4 v_color;
out vec3 v_tangent;
out vec3 v_bitangent;

void main() {
    vec4 w = a_model * vec4(a_position, 1.0);
    v_world = w.xyz;
    v_normal = a_normal_matrix * a_normal;
    // The bitangent is built in the mesh's space and carried by the model matrix as the tangent
    // is, so a mirroring node transform does not turn the frame over.
    v_tangent = mat3(a_model) * a_tangent.xyz;
    v_bitangent = mat3(a_model) * (cross(a_normal, a_tangent.xyz) * a_tangent.w);
    v_uv = (u_uv_transform * vec3(u_uv_set == 1 ? a_uv1 : a_uv, 1.0)).xy;
    v_uv0 = a_uv;
    v_uv1 = a_uv1;
    v_color = a_color;
    gl_Position = u_view_projection * w;
}

// A glTF 2.0 model as the models plugin draws it: parsed by tinygltf, then checked by us for
// everything tinygltf lets through, flattened to one vertex and one index array, with its node
// hierarchy, skins and animations kept for posing on the CPU. No GL here, so the loading path
// can be unit-tested and fuzzed on its own.
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace models {

// Refusals happen before the memory they guard is spent: from headers, accessor counts and
// image headers, never after decoding.
struct Limits {
    uint64_t max_file_bytes = 64ull << 20;           // the .gltf/.glb and each external buffer
    uint64_t max_vertices = 1u << 20;                // summed over every primitive, after repair
    uint32_t max_joints = 256;                       // per skin
    uint64_t max_texture_pixels = 4096ull * 4096ull; // per image
};

// A refused model: the message names the file, the glTF object (mesh/accessor/node index) and
// the defect.
class ModelError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct Vertex { // the GPU's layout: 72 bytes
    float position[3];
    float normal[3];
    float uv[2];      // TEXCOORD_0
    float uv1[2];     // TEXCOORD_1
    float color[4];   // COLOR_0, linear RGBA (opaque white when absent)
    float tangent[4]; // xyz and the bitangent's sign in w: TANGENT, else generated for a normal map, else 0
};

struct Skinning { // parallel to `vertices` when the model has skins
    uint16_t joints[4];
    float weights[4];
};

struct Primitive {
    uint32_t first_index = 0, index_count = 0;   // triangles in Model::indices
    uint32_t first_vertex = 0, vertex_count = 0; // its own range of Model::vertices
    int material = -1;                           // -1: the default material
    bool skinned = false;                        // has JOINTS_0 and WEIGHTS_0
    int morph = -1;                              // into Model::morphs when it has morph targets
    glm::vec3 lo{0}, hi{0};                      // bind-pose bounds of its vertices, mesh space
};

// A primitive's morph targets, per drawn vertex: target t's delta of vertex j (of the
// primitive's range) at [t * count + j].
struct Morph {
    uint32_t first_vertex = 0, count = 0, targets = 0;
    int node = -1; // whose weights it takes: the first node that draws its mesh
    // normal empty when the mesh has flat normals; tangent empty when it has no TANGENT attribute
    std::vector<glm::vec3> position, normal, tangent;
};

// GL's enums, as glTF stores them; an absent filter is the spec's "auto": linear, mipmapped.
struct Sampler {
    int mag_filter = 0x2601;              // GL_LINEAR
    int min_filter = 0x2703;              // GL_LINEAR_MIPMAP_LINEAR
    int wrap_s = 0x2901, wrap_t = 0x2901; // GL_REPEAT
};

// A material's texture: which image, read through which sampler, from which TEXCOORD_n.
struct TextureRef {
    int texture = -1;             // into Model::textures (an image); -1: none
    int sampler = -1;             // into Model::samplers; -1: the defaults
    int tex_coord = 0;            // which TEXCOORD_n the texture reads (0 or 1)
    glm::mat3 uv_transform{1.0f}; // KHR_texture_transform: offset * rotation * scale
};

// glTF's metallic-roughness material. Colour textures (base, emissive) hold sRGB, the others
// linear data.
struct Material : TextureRef { // the base colour texture
    glm::vec4 base_color{1.0f};
    float metallic = 1.0f, roughness = 1.0f;
    TextureRef metallic_roughness; // B: metallic, G: roughness (multiplying the factors)
    TextureRef normal;             // tangent-space normals
    float normal_scale = 1.0f;     // scales the map's x and y
    TextureRef occlusion;          // R: ambient occlusion
    float occlusion_strength = 1.0f;
    glm::vec3 emissive{0.0f}; // emissiveFactor times KHR_materials_emissive_strength
    TextureRef emissive_map;
    bool double_sided = false; // else back faces are culled
    bool mask = false;         // alphaMode MASK
    float cutoff = 0.5f;
    bool blend = false; // alphaMode BLEND: drawn blended after the opaque scene
};

struct Texture { // 8-bit RGBA, rows top to bottom
    uint32_t width = 0, height = 0;
    std::vector<uint8_t> rgba;
    bool srgb = false, linear = false; // read as colour (base, emissive), as data (the others)
};

struct Node {
    glm::vec3 translation{0.0f};
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
    glm::vec3 scale{1.0f};
    bool has_matrix = false;
    glm::mat4 matrix{1.0f};
    int parent = -1;
    std::vector<int> children;
    int mesh = -1, skin = -1;
    std::vector<float> weights; // morph target weights at rest: the node's, else its mesh's, else 0
};

struct Skin {
    std::vector<int> joints;             // node indices
    std::vector<glm::mat4> inverse_bind; // one per joint
};

struct Channel {
    int node = -1;
    enum Path { translation, rotation, scale, weights } path = translation;
    enum Interpolation { linear, step, cubic } interpolation = linear;
    uint32_t width = 3;       // numbers per value: 3, 4 (rotation, x y z w) or the morph targets
    std::vector<float> times; // seconds, non-decreasing
    // Per key: one value, or for CUBICSPLINE in-tangent, value, out-tangent (glTF's order).
    std::vector<float> values;
};

struct Animation {
    std::string name;
    std::vector<Channel> channels;
    float duration = 0.0f;
};

// One mesh node drawn: its primitives, placed by the node (a skinned one by its joints).
struct Draw {
    int node;
    std::vector<uint32_t> primitives;
    int skin = -1;
};

struct Model {
    std::string name; // the file, for messages
    std::vector<Vertex> vertices;
    std::vector<Skinning> skinning; // empty, or one per vertex
    std::vector<uint32_t> indices;
    std::vector<Primitive> primitives;
    std::vector<Material> materials;
    std::vector<Texture> textures;
    std::vector<Sampler> samplers;
    std::vector<Node> nodes;
    std::vector<int> roots; // of the default scene
    std::vector<Skin> skins;
    std::vector<Morph> morphs;
    std::vector<Animation> animations;
    std::vector<Draw> draws;
    std::vector<std::string> warnings; // what was repaired, each naming the object
};

// Reads a file that the model names (an external buffer), relative to the model's folder;
// throws with a message naming it. Given the relative uri as written in the model.
using ReadFile = std::function<std::vector<unsigned char>(const std::string &uri, uint64_t max_bytes)>;
// Decodes an encoded image (PNG or JPEG: embedded in the model or read from an external file
// through ReadFile) to 8-bit RGBA, refusing from its header an image over max_pixels; `name`
// ("model.glb: image 0") opens every message it throws.
using DecodeImage =
    std::function<Texture(const std::string &name, const std::vector<unsigned char> &bytes, uint64_t max_pixels)>;

// Parses and validates `bytes` (a .gltf or a .glb) named `name` in messages. Throws ModelError.
Model load_model(const std::string &name, const std::vector<unsigned char> &bytes, const Limits &limits,
                 const ReadFile &read_file, const DecodeImage &decode_image);

// Per-vertex tangents (Vertex::tangent, handedness sign in w) for vertices [first, first + count)
// of `vertices` from the triangles `indices` (absolute vertex indices) and TEXCOORD_`uv_set`:
// each triangle's u and v directions in position space (Lengyel's method), summed at its
// vertices, the u direction made orthogonal to the vertex normal, the sign from where the summed
// v direction lies against normal x tangent (glTF's bitangent points up the image, against v), so
// mirrored UVs give the other sign. A vertex no triangle with non-degenerate UVs touches gets a
// tangent perpendicular to its normal, sign +1.
void generate_tangents(std::vector<Vertex> &vertices, uint32_t first, uint32_t count, const uint32_t *indices,
                       size_t index_count, int uv_set);

// World matrices (model space) of every node, posed by `animation` (-1: the rest pose) at
// `time` seconds, looped over the animation's duration.
std::vector<glm::mat4> pose_nodes(const Model &model, int animation, double time);

// Morph target weights of every node (Node::weights at rest) posed by `animation` at `time`.
std::vector<std::vector<float>> pose_weights(const Model &model, int animation, double time);

// The vertices morphed by `weights` (from pose_weights; null: the rest weights), then every
// skinned primitive moved by its joints' `world` matrices (from pose_nodes); the rest are
// copied. Posed skinned vertices are in model space, the others in their mesh's.
void skin_vertices(const Model &model, const std::vector<glm::mat4> &world, std::vector<Vertex> &out,
                   const std::vector<std::vector<float>> *weights = nullptr);

// One channel's value at `time` seconds (clamped to its keys): STEP, LINEAR (rotations by
// slerp) or CUBICSPLINE (the spec's Hermite form, tangents scaled by the key interval;
// rotations normalised after). Writes channel.width numbers.
void sample_channel(const Channel &channel, float time, float *out);

// Model-space bounds of what the draws cover for the posed `world` and `vertices`; false when
// nothing is drawn.
bool model_bounds(const Model &model, const std::vector<glm::mat4> &world, const std::vector<Vertex> &vertices,
                  glm::vec3 &lo, glm::vec3 &hi);

} // namespace models

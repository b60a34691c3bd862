// The loading path without GL: the Khronos samples load as they should, every malformed file
// of the glTF-Validator and tinygltf suites is loaded or refused with a message that names the
// file (never a crash: CI runs this under ASan+UBSan), the defects tinygltf 2.7.0 lets through
// are caught, limits refuse before memory is spent, and the Fox poses differently over time.
#include "gltf_model.hpp"

#include "image/image.hpp"

#include <glm/gtc/type_ptr.hpp>
#include <gtest/gtest.h>
#include <meshoptimizer.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

namespace fs = std::filesystem;
using namespace models;

namespace {
fs::path external() { return fs::path(ATOLL_SOURCE_DIR) / "tests/data/gltf"; }

std::vector<unsigned char> read_bytes(const fs::path &p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The host's image service does this for the plugin: the same reader, from memory.
Texture decode_image(const std::string &name, const std::vector<unsigned char> &bytes, uint64_t max_pixels) {
    atl::image::ReadLimits lim;
    lim.max_pixels = max_pixels;
    const auto raw = atl::image::read_raw_memory(bytes.data(), bytes.size(), name, atl::image::all_channels, lim);
    Texture t;
    t.width = raw.width, t.height = raw.height;
    t.rgba.resize(size_t(t.width) * t.height * 4, 255);
    for (size_t i = 0; i < size_t(t.width) * t.height; ++i)
        for (uint32_t c = 0; c < std::min(raw.channels, 4u); ++c)
            t.rgba[i * 4 + c] = uint8_t(raw.pixels[i * raw.channels + c] * 255.0f + 0.5f);
    return t;
}

// What the plugin does through the host's services, done here on plain files (same rules:
// relative, no '..').
Model load_file(const fs::path &path, const Limits &limits = {}) {
    const fs::path dir = path.parent_path();
    auto read = [&](const std::string &uri, uint64_t max_bytes) {
        if (uri.empty() || fs::path(uri).is_absolute() || uri.find("..") != std::string::npos)
            throw std::runtime_error("file path '" + uri + "' is refused");
        if (!fs::is_regular_file(dir / uri)) throw std::runtime_error("file '" + uri + "' does not exist");
        if (fs::file_size(dir / uri) > max_bytes) throw std::runtime_error("file '" + uri + "' is over the limit");
        return read_bytes(dir / uri);
    };
    return load_model(path.filename().string(), read_bytes(path), limits, read, decode_image);
}

std::string refusal(const std::string &text, const Limits &limits = {}) {
    try {
        load_model("test.gltf", std::vector<unsigned char>(text.begin(), text.end()), limits, {}, decode_image);
    } catch (const ModelError &e) {
        return e.what();
    }
    return "";
}
std::vector<std::string> warnings(const std::string &text) {
    return load_model("test.gltf", std::vector<unsigned char>(text.begin(), text.end()), {}, {}, {}).warnings;
}

// A triangle (3 float positions: 36 bytes) plus 6 u16 indices (12 bytes), base64 in a data URI;
// `mesh` is the primitive's JSON, `extra` more top-level members.
std::string triangle_gltf(const std::string &primitive, const std::string &extra = "",
                          const char *positions = nullptr) {
    // Positions (0,0,0) (1,0,0) (0,1,0), then indices 0 1 2 0 1 2.
    const std::string data = positions ? positions : "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAABAAIAAAABAAIA";
    return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
      "buffers": [{"byteLength": 48, "uri": "data:application/octet-stream;base64,)" +
           data + R"("}],
      "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 12}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
                    {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"},
                    {"bufferView": 1, "componentType": 5123, "count": 2, "type": "SCALAR"},
                    {"bufferView": 1, "componentType": 5123, "count": 4, "type": "SCALAR"}],
      "meshes": [{"primitives": [)" +
           primitive + "]}]" + extra + "}";
}
} // namespace

TEST(GltfModelTest, LoadsTheKhronosSamples) {
    const Model box = load_file(external() / "gltf-samples/Box/Box.gltf");
    EXPECT_EQ(box.vertices.size(), 24u);
    EXPECT_EQ(box.indices.size(), 36u);
    EXPECT_TRUE(box.warnings.empty()) << box.warnings[0];
    EXPECT_TRUE(box.textures.empty() || box.textures[0].rgba.empty());
    const Model textured = load_file(external() / "gltf-samples/BoxTextured/BoxTextured.gltf");
    ASSERT_EQ(textured.textures.size(), 1u);
    EXPECT_GT(textured.textures[0].width, 0u);
    ASSERT_EQ(textured.materials.size(), 1u);
    EXPECT_EQ(textured.materials[0].texture, 0);
    const Model fox = load_file(external() / "gltf-samples/Fox/Fox.gltf");
    EXPECT_EQ(fox.vertices.size(), 1728u);
    ASSERT_EQ(fox.skins.size(), 1u);
    EXPECT_EQ(fox.animations.size(), 3u);
    EXPECT_EQ(fox.textures.at(0).width, 1024u);
    EXPECT_EQ(fox.skinning.size(), fox.vertices.size());
}

// The rest pose skinned gives the bind-pose vertices back; the walk moves them, differently at
// two times, and loops over its duration.
TEST(GltfModelTest, FoxSkinsAndAnimates) {
    const Model fox = load_file(external() / "gltf-samples/Fox/Fox.gltf");
    std::vector<Vertex> rest, a, b, looped;
    skin_vertices(fox, pose_nodes(fox, -1, 0.0), rest);
    double rest_error = 0;
    for (size_t i = 0; i < rest.size(); ++i)
        for (int c = 0; c < 3; ++c)
            rest_error = std::max(rest_error, double(std::abs(rest[i].position[c] - fox.vertices[i].position[c])));
    EXPECT_LT(rest_error, 0.05) << "skinning the rest pose should give the mesh as modelled";
    int walk = -1;
    for (size_t k = 0; k < fox.animations.size(); ++k)
        if (fox.animations[k].name == "Walk") walk = int(k);
    ASSERT_GE(walk, 0);
    const float duration = fox.animations[size_t(walk)].duration;
    skin_vertices(fox, pose_nodes(fox, walk, 0.1), a);
    skin_vertices(fox, pose_nodes(fox, walk, 0.4), b);
    skin_vertices(fox, pose_nodes(fox, walk, 0.1 + 3.0 * duration), looped);
    double moved = 0, loop_error = 0;
    for (size_t i = 0; i < a.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            moved = std::max(moved, double(std::abs(a[i].position[c] - b[i].position[c])));
            loop_error = std::max(loop_error, double(std::abs(a[i].position[c] - looped[i].position[c])));
            ASSERT_TRUE(std::isfinite(a[i].position[c]));
        }
    EXPECT_GT(moved, 1.0) << "the legs move by more than a unit (the fox is ~100 units long)";
    EXPECT_LT(loop_error, 0.05);
    glm::vec3 lo, hi;
    ASSERT_TRUE(model_bounds(fox, pose_nodes(fox, walk, 0.1), a, lo, hi));
    EXPECT_GT(hi.y - lo.y, 10.0f);
    // The cost of one frame's pose (printed for the README, never asserted).
    const auto start = std::chrono::steady_clock::now();
    const int n = 200;
    for (int k = 0; k < n; ++k) {
        const auto world = pose_nodes(fox, walk, 0.01 * k);
        skin_vertices(fox, world, a);
        model_bounds(fox, world, a, lo, hi);
    }
    std::printf("Fox pose + skin + bounds: %.3f ms a frame (mean of %d)\n",
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / n, n);
}

// Every file is loaded or refused with its name in the message; no crash, no out-of-bounds read
// (ASan in CI). Files whose defect this loader must catch are listed with what the message says.
TEST(GltfModelTest, MalformedSuitesLoadOrRefuseByName) {
    // By folder/file: what the message must say (the tinygltf ones as its own tests expect).
    const std::map<std::string, std::string> must_refuse = {
        {"mesh_data/index_buffer_oob.gltf", "past the"},
        {"buffer_view/invalid_length.gltf", "bufferView 0: bytes 0..5 run past buffer 0"},
        {"buffer_view/unresolved_buffer.gltf", "bufferView 0: buffer 1 does not exist"},
        {"buffer/not_found.gltf", "not_found.bin"},
        {"glb/chunk_too_big.glb", "GLB"},
        {"glb/empty_file.glb", "empty"},
        {"glb/invalid_version.glb", "GLB"},
        {"glb/length_mismatch.glb", "GLB header says 49 bytes"},
        {"glb/truncated_chunk_data.glb", "GLB"},
        {"glb/truncated_chunk_header.glb", "GLB"},
        {"glb/empty_json_chunk.glb", "GLB JSON chunk is empty"},
        {"glb/only_bin_chunk.glb", "not the JSON chunk"},
        {"json/empty_file.gltf", "empty"},
        {"json/invalid_syntax.gltf", ""},
        {"BoundsChecking/invalid-primitive-indices.gltf", "out of bounds"},
        {"BoundsChecking/invalid-buffer-view-index.gltf", "accessor[0] invalid bufferView"},
        {"BoundsChecking/invalid-buffer-index.gltf", "buffer \"1\" not found"},
        {"BoundsChecking/integer-out-of-bounds.gltf", "not a positive integer"},
    };
    size_t loaded = 0, refused = 0;
    for (const char *suite : {"gltf-validator", "tinygltf"})
        for (const auto &entry : fs::recursive_directory_iterator(external() / suite)) {
            const fs::path p = entry.path();
            if (p.extension() != ".gltf" && p.extension() != ".glb") continue;
            const std::string name = p.filename().string();
            std::string message;
            try {
                const Model m = load_file(p);
                ++loaded;
                for (const auto &w : m.warnings) EXPECT_EQ(w.rfind(name, 0), 0u) << w;
            } catch (const ModelError &e) {
                message = e.what();
                ++refused;
                EXPECT_EQ(message.rfind(name + ": ", 0), 0u) << "the message should begin with the file: " << message;
            }
            std::printf("%-48s %s\n",
                        (std::string(suite) + "/" + p.parent_path().filename().string() + "/" + name).c_str(),
                        message.empty() ? "loaded" : message.c_str());
            const auto it = must_refuse.find(p.parent_path().filename().string() + "/" + name);
            if (it != must_refuse.end()) {
                EXPECT_FALSE(message.empty()) << name << " should be refused";
                EXPECT_NE(message.find(it->second), std::string::npos) << name << ": " << message;
            }
        }
    std::printf("%zu loaded, %zu refused\n", loaded, refused);
    EXPECT_GT(loaded, 10u);
    EXPECT_GT(refused, 30u);
}

// What tinygltf 2.7.0 accepts without an error, caught here with the object's index.
TEST(GltfModelTest, CatchesWhatTinygltfLetsThrough) {
    EXPECT_EQ(refusal(triangle_gltf(R"({"attributes": {"POSITION": 0}, "indices": 1})")), "") << "0 1 2 0 1 2 is fine";
    // An index past the vertex count (2 vertices, index 2).
    std::string oob = triangle_gltf(R"({"attributes": {"POSITION": 0}, "indices": 1})");
    oob.replace(oob.find(R"("count": 3)"), 10, R"("count": 2)");
    EXPECT_NE(refusal(oob).find("mesh 0 primitive 0 indices: accessor 1 element 2 is 2, past the 2 vertices"),
              std::string::npos)
        << refusal(oob);
    // An accessor past its buffer view.
    std::string past = triangle_gltf(R"({"attributes": {"POSITION": 0}})");
    past.replace(past.find(R"("count": 3)"), 10, R"("count": 4)");
    EXPECT_NE(refusal(past).find("accessor 0: 4 elements"), std::string::npos) << refusal(past);
    // Vertex counts that are not a multiple of 3 for TRIANGLES (4 indices).
    EXPECT_NE(refusal(triangle_gltf(R"({"attributes": {"POSITION": 0}, "indices": 3})"))
                  .find("4 indices is not a multiple of 3"),
              std::string::npos);
    // Degenerate strips and fans (2 indices) are dropped with a warning.
    const auto strip = warnings(
        triangle_gltf(R"({"attributes": {"POSITION": 0}, "indices": 2, "mode": 5}, {"attributes": {"POSITION": 0}})"));
    ASSERT_EQ(strip.size(), 1u);
    EXPECT_NE(strip[0].find("mesh 0 primitive 0: a triangle strip of 2 indices draws nothing; dropped"),
              std::string::npos)
        << strip[0];
    const auto fan = warnings(
        triangle_gltf(R"({"attributes": {"POSITION": 0}, "indices": 2, "mode": 6}, {"attributes": {"POSITION": 0}})"));
    ASSERT_EQ(fan.size(), 1u);
    // Node cycles.
    std::string cycle = triangle_gltf(R"({"attributes": {"POSITION": 0}})");
    cycle.replace(cycle.find(R"("nodes": [{"mesh": 0}])"), 22,
                  R"("nodes": [{"mesh": 0}, {"children": [2]}, {"children": [1]}])");
    EXPECT_NE(refusal(cycle).find("node"), std::string::npos) << refusal(cycle);
    EXPECT_NE(refusal(cycle).find("cycle"), std::string::npos) << refusal(cycle);
    // Non-finite positions: (NaN, 0, 0) as the first vertex; its triangle is skipped, and with
    // no triangle left the primitive is dropped.
    const auto nan =
        warnings(triangle_gltf(R"({"attributes": {"POSITION": 0}}, {"attributes": {"POSITION": 0}, "indices": 1})", "",
                               "AADA/wAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAABAAIAAAABAAIA"));
    ASSERT_GE(nan.size(), 1u);
    EXPECT_NE(
        nan[0].find(
            "mesh 0 primitive 0 POSITION: accessor 0 has 1 non-finite vertices; 1 triangles using them are skipped"),
        std::string::npos)
        << nan[0];
    // Missing asset, glTF 1.0.
    std::string no_asset = triangle_gltf(R"({"attributes": {"POSITION": 0}})");
    no_asset.replace(no_asset.find(R"("asset": {"version": "2.0"}, )"), 29, "");
    EXPECT_NE(refusal(no_asset), "");
    std::string v1 = triangle_gltf(R"({"attributes": {"POSITION": 0}})");
    v1.replace(v1.find(R"("2.0")"), 5, R"("1.0")");
    EXPECT_NE(refusal(v1).find("glTF 1.0"), std::string::npos) << refusal(v1);
    // Flat normals when NORMAL is absent: one face normal per triangle, +z here.
    const Model flat = load_model("flat.gltf",
                                  [] {
                                      const auto s = triangle_gltf(R"({"attributes": {"POSITION": 0}})");
                                      return std::vector<unsigned char>(s.begin(), s.end());
                                  }(),
                                  {}, {}, {});
    ASSERT_EQ(flat.vertices.size(), 3u);
    EXPECT_FLOAT_EQ(flat.vertices[0].normal[2], 1.0f);
}

// Each limit refuses the Fox with a message that names the limit.
TEST(GltfModelTest, LimitsRefuseBeforeLoading) {
    const fs::path fox = external() / "gltf-samples/Fox/Fox.gltf";
    auto refused = [&](const Limits &lim) {
        try {
            load_file(fox, lim);
        } catch (const ModelError &e) {
            return std::string(e.what());
        }
        return std::string();
    };
    Limits l;
    l.max_vertices = 1000;
    EXPECT_NE(refused(l).find("max_vertices"), std::string::npos) << refused(l);
    l = {};
    l.max_joints = 4;
    EXPECT_NE(refused(l).find("skin 0: 24 joints is over the limit of 4 (max_joints)"), std::string::npos)
        << refused(l);
    l = {};
    l.max_texture_pixels = 512 * 512;
    EXPECT_NE(refused(l).find("Fox.gltf: image 0: declares 1024x1024 pixels"), std::string::npos) << refused(l);
    EXPECT_NE(refused(l).find("(max_texture_pixels is 262144)"), std::string::npos) << refused(l);
    l = {};
    l.max_file_bytes = 1000;
    EXPECT_NE(refused(l).find("max_file_bytes"), std::string::npos) << refused(l);
    EXPECT_EQ(refused({}), "");
}

// Every image goes through the one decoder: CesiumMan's JPEG embedded in its .glb decodes to the
// same pixels as the external JPEG of its .gltf copy; an embedded PNG (BoxTextured) decodes; a
// damaged embedded JPEG and one over max_texture_pixels are refused by name, from the header.
TEST(GltfModelTest, EmbeddedAndExternalImagesDecodeThroughOneReader) {
    const Model glb = load_file(external() / "gltf-samples-2/CesiumMan/glTF-Binary/CesiumMan.glb");
    const Model gltf = load_file(external() / "gltf-samples-2/CesiumMan/glTF/CesiumMan.gltf");
    ASSERT_EQ(glb.textures.size(), 1u);
    ASSERT_EQ(gltf.textures.size(), 1u);
    EXPECT_EQ(glb.textures[0].width, 1024u);
    EXPECT_EQ(glb.textures[0].height, 1024u);
    EXPECT_TRUE(glb.textures[0].rgba == gltf.textures[0].rgba)
        << "the embedded and the external JPEG decode differently";
    ASSERT_EQ(glb.materials.size(), 1u);
    EXPECT_EQ(glb.materials[0].texture, 0);
    const Model box = load_file(external() / "gltf-samples/BoxTextured/BoxTextured.gltf");
    ASSERT_EQ(box.textures.size(), 1u);
    EXPECT_EQ(box.textures[0].width, 211u);

    const std::string damaged =
        triangle_gltf(R"({"attributes": {"POSITION": 0}, "material": 0})",
                      R"(, "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
        "textures": [{"source": 0}], "images": [{"uri": "data:image/jpeg;base64,/9j/4AAQSkZJRgABAQAAAQABAAD/2wBDAP8="}])");
    EXPECT_NE(refusal(damaged).find("test.gltf: image 0: damaged jpeg image"), std::string::npos) << refusal(damaged);
    Limits small;
    small.max_texture_pixels = 512 * 512;
    try {
        load_file(external() / "gltf-samples-2/CesiumMan/glTF-Binary/CesiumMan.glb", small);
        ADD_FAILURE() << "a 1024x1024 embedded JPEG passed max_texture_pixels 512x512";
    } catch (const ModelError &e) {
        EXPECT_NE(std::string(e.what()).find("CesiumMan.glb: image 0: declares 1024x1024 pixels"), std::string::npos)
            << e.what();
        EXPECT_NE(std::string(e.what()).find("too_large"), std::string::npos) << e.what();
    }
}

// tinygltf passes an image's buffer view to the decoder without checking that the view lies
// inside its buffer (a fuzzer finding: stb read past the 8 bytes here).
TEST(GltfModelTest, ImageViewPastItsBufferIsRefused) {
    const std::string text = R"({"asset": {"version": "2.0"},
        "buffers": [{"byteLength": 8, "uri": "data:application/octet-stream;base64,iVBORw0KGgo="}],
        "bufferViews": [{"buffer": 0, "byteLength": 73}], "images": [{"bufferView": 0, "mimeType": "image/png"}]})";
    EXPECT_NE(refusal(text).find("test.gltf: image 0: bufferView 0 (bytes 0..73) runs past buffer 0 of 8 bytes"),
              std::string::npos)
        << refusal(text);
    std::string inside = text;
    inside.replace(inside.find(R"("byteLength": 73)"), 16, R"("byteLength": 8)");
    EXPECT_EQ(refusal(inside).find("runs past"), std::string::npos) << refusal(inside);
}

namespace {
std::string base64(const std::vector<unsigned char> &in) {
    static const char *k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < in.size(); i += 3) {
        const uint32_t n = (uint32_t(in[i]) << 16) | (i + 1 < in.size() ? uint32_t(in[i + 1]) << 8 : 0) |
                           (i + 2 < in.size() ? in[i + 2] : 0);
        out += k[(n >> 18) & 63], out += k[(n >> 12) & 63];
        out += i + 1 < in.size() ? k[(n >> 6) & 63] : '=';
        out += i + 2 < in.size() ? k[n & 63] : '=';
    }
    return out;
}
template <class T>
void append(std::vector<unsigned char> &b, std::initializer_list<T> values) {
    for (T v : values) {
        const auto *p = reinterpret_cast<const unsigned char *>(&v);
        b.insert(b.end(), p, p + sizeof v);
    }
}
// One triangle on node 0, whose translation an animation moves from x = 0 at t = 0 to x = 4 at
// t = 1, with the given interpolation.
std::string animated_gltf(const char *interpolation) {
    std::vector<unsigned char> b;
    append<float>(b, {0, 0, 0, 1, 0, 0, 0, 1, 0}); // 36: positions
    append<float>(b, {0, 1});                      // 8: key times
    append<float>(b, {0, 0, 0, 4, 0, 0});          // 24: translations
    return std::string(R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
      "buffers": [{"byteLength": 68, "uri": "data:application/octet-stream;base64,)") +
           base64(b) + R"("}],
      "bufferViews": [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 8}, {"buffer": 0, "byteOffset": 44, "byteLength": 24}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
                    {"bufferView": 1, "componentType": 5126, "count": 2, "type": "SCALAR"},
                    {"bufferView": 2, "componentType": 5126, "count": 2, "type": "VEC3"}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
      "animations": [{"channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}],
                      "samplers": [{"input": 1, "output": 2, "interpolation": ")" +
           interpolation + R"("}]}]})";
}
} // namespace

namespace {
// CUBICSPLINE keys at t = 0 and 2 (so the interval td = 2): values x = 0 and 1, key 0's
// out-tangent x = 3, key 1's in-tangent 0; the unused in-tangent of key 0 and out-tangent of key
// 1 are 9, so reading the wrong slot shows.
std::string cubic_gltf() {
    std::vector<unsigned char> b;
    append<float>(b, {0, 0, 0, 1, 0, 0, 0, 1, 0});
    append<float>(b, {0, 2});
    append<float>(b, {9, 9, 9, 0, 0, 0, 3, 0, 0, /* key 1 */ 0, 0, 0, 1, 0, 0, 9, 9, 9});
    return std::string(R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
      "buffers": [{"byteLength": 116, "uri": "data:application/octet-stream;base64,)") +
           base64(b) + R"("}],
      "bufferViews": [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 8}, {"buffer": 0, "byteOffset": 44, "byteLength": 72}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
                    {"bufferView": 1, "componentType": 5126, "count": 2, "type": "SCALAR"},
                    {"bufferView": 2, "componentType": 5126, "count": 6, "type": "VEC3"}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
      "animations": [{"channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}],
                      "samplers": [{"input": 1, "output": 2, "interpolation": "CUBICSPLINE"}]}]})";
}

// The spec's Hermite form (glTF 2.0, Appendix C) for one component.
float hermite(float s, float td, float v0, float b0, float v1, float a1) {
    return (2 * s * s * s - 3 * s * s + 1) * v0 + td * (s * s * s - 2 * s * s + s) * b0 +
           (-2 * s * s * s + 3 * s * s) * v1 + td * (s * s * s - s * s) * a1;
}
} // namespace

// CUBICSPLINE: the key values at the keys, the spec's formula between them (tangents scaled by
// the key interval: without the scaling t = 1 gives 0.875, played linear 0.5), rotations
// normalised after; InterpolationTest's cubic channels hit their keys exactly.
TEST(GltfModelTest, CubicSplineFollowsTheSpec) {
    const std::string text = cubic_gltf();
    const Model m = load_model("cubic.gltf", std::vector<unsigned char>(text.begin(), text.end()), {}, {}, {});
    ASSERT_EQ(m.animations.size(), 1u);
    const Channel &c = m.animations[0].channels.at(0);
    EXPECT_EQ(c.interpolation, Channel::cubic);
    for (const float t : {0.0f, 0.5f, 1.0f, 1.5f}) {
        const glm::mat4 world = pose_nodes(m, 0, t)[0];
        EXPECT_FLOAT_EQ(world[3][0], hermite(t / 2, 2, 0, 3, 1, 0)) << "t " << t;
        EXPECT_FLOAT_EQ(world[3][1], 0.0f) << "t " << t;
    }
    EXPECT_FLOAT_EQ(pose_nodes(m, 0, 1.0)[0][3][0], 1.25f);
    float v[4];
    sample_channel(c, 2.0f, v);
    EXPECT_FLOAT_EQ(v[0], 1.0f) << "the last key's value";

    Channel r;
    r.path = Channel::rotation, r.interpolation = Channel::cubic, r.width = 4, r.times = {0, 1};
    const float h = std::sqrt(0.5f);
    r.values = {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, /* key 1 */ 0, 0, 0, 0, 0, 0, h, h, 0, 0, 0, 0};
    sample_channel(r, 0.5f, v);
    const glm::vec4 expected = glm::normalize(glm::vec4(0, 0, 0.5f * h, 0.5f + 0.5f * h));
    for (int e = 0; e < 4; ++e) EXPECT_NEAR(v[e], expected[e], 1e-6f) << e;

    const Model interp = load_file(external() / "gltf-samples-2/InterpolationTest/glTF/InterpolationTest.gltf");
    size_t cubic = 0;
    for (const Animation &a : interp.animations)
        for (const Channel &ch : a.channels) {
            if (ch.interpolation != Channel::cubic) continue;
            ++cubic;
            std::vector<float> out(ch.width);
            for (size_t k = 0; k < ch.times.size(); ++k) {
                sample_channel(ch, ch.times[k], out.data());
                float len = 0;
                for (uint32_t e = 0; e < ch.width; ++e)
                    len += ch.values[(3 * k + 1) * ch.width + e] * ch.values[(3 * k + 1) * ch.width + e];
                for (uint32_t e = 0; e < ch.width; ++e) {
                    const float key =
                        ch.values[(3 * k + 1) * ch.width + e] / (ch.path == Channel::rotation ? std::sqrt(len) : 1.0f);
                    EXPECT_NEAR(out[e], key, 1e-5f) << a.name << " key " << k;
                }
            }
        }
    EXPECT_EQ(cubic, 3u) << "InterpolationTest has a CUBICSPLINE translation, rotation and scale";
}

TEST(GltfModelTest, LinearAndStepInterpolation) {
    for (const char *how : {"LINEAR", "STEP"}) {
        const std::string text = animated_gltf(how);
        const Model m = load_model("anim.gltf", std::vector<unsigned char>(text.begin(), text.end()), {}, {}, {});
        ASSERT_EQ(m.animations.size(), 1u);
        EXPECT_FLOAT_EQ(m.animations[0].duration, 1.0f);
        const float x = pose_nodes(m, 0, 0.25)[0][3][0];
        EXPECT_FLOAT_EQ(x, std::string(how) == "STEP" ? 0.0f : 1.0f) << how;
        EXPECT_FLOAT_EQ(pose_nodes(m, -1, 0.25)[0][3][0], 0.0f) << "the rest pose";
    }
}

// AnimatedMorphCube: two POSITION/NORMAL/TANGENT targets, weights animated LINEAR. A vertex the
// targets move is where its base position plus the weighted deltas puts it, read here straight
// from the file's buffer, at a key and mid-way between two keys; the rest weights (the mesh's:
// 0, 0) leave it at its base.
TEST(GltfModelTest, MorphTargetsFollowTheirWeights) {
    const fs::path file = external() / "gltf-samples-2/AnimatedMorphCube/glTF/AnimatedMorphCube.gltf";
    const Model m = load_file(file);
    const auto doc = nlohmann::json::parse(read_bytes(file));
    const auto bin = read_bytes(file.parent_path() / doc["buffers"][0]["uri"].get<std::string>());
    auto floats = [&](int accessor) {
        const auto &a = doc["accessors"][accessor];
        const auto &v = doc["bufferViews"][a["bufferView"].get<int>()];
        const size_t at = v.value("byteOffset", 0) + a.value("byteOffset", 0);
        const size_t n = a["count"].get<size_t>() * (a["type"] == "VEC3" ? 3 : 1);
        std::vector<float> out(n);
        std::memcpy(out.data(), bin.data() + at, n * 4);
        return out;
    };
    const auto &prim = doc["meshes"][0]["primitives"][0];
    const auto base = floats(prim["attributes"]["POSITION"].get<int>());
    const auto d0 = floats(prim["targets"][0]["POSITION"].get<int>()),
               d1 = floats(prim["targets"][1]["POSITION"].get<int>());
    const auto times = floats(doc["animations"][0]["samplers"][0]["input"].get<int>());
    const auto keys = floats(doc["animations"][0]["samplers"][0]["output"].get<int>());
    size_t vertex = 0; // the one the targets move most
    for (size_t i = 0; i < base.size() / 3; ++i)
        if (std::abs(d0[i * 3 + 1]) + std::abs(d1[i * 3 + 1]) >
            std::abs(d0[vertex * 3 + 1]) + std::abs(d1[vertex * 3 + 1]))
            vertex = i;
    size_t key = 0; // the key with the largest weights
    for (size_t k = 0; k < times.size(); ++k)
        if (keys[2 * k] + keys[2 * k + 1] > keys[2 * key] + keys[2 * key + 1]) key = k;
    ASSERT_GT(keys[2 * key] + keys[2 * key + 1], 0.5f);
    ASSERT_EQ(m.morphs.size(), 1u);
    ASSERT_EQ(m.vertices.size(), base.size() / 3) << "indexed with normals: drawn vertex i is glTF vertex i";
    auto posed = [&](double t, int animation) {
        std::vector<Vertex> out;
        const auto weights = pose_weights(m, animation, t);
        skin_vertices(m, pose_nodes(m, animation, t), out, &weights);
        return glm::make_vec3(out[vertex].position);
    };
    auto expected = [&](float w0, float w1) {
        return glm::vec3(base[vertex * 3] + w0 * d0[vertex * 3] + w1 * d1[vertex * 3],
                         base[vertex * 3 + 1] + w0 * d0[vertex * 3 + 1] + w1 * d1[vertex * 3 + 1],
                         base[vertex * 3 + 2] + w0 * d0[vertex * 3 + 2] + w1 * d1[vertex * 3 + 2]);
    };
    auto near = [](const glm::vec3 &a, const glm::vec3 &b) { return glm::length(a - b) < 1e-6f; };
    const glm::vec3 at_key = posed(times[key], 0);
    EXPECT_TRUE(near(at_key, expected(keys[2 * key], keys[2 * key + 1])))
        << at_key.y << " vs " << expected(keys[2 * key], keys[2 * key + 1]).y;
    const size_t next = key + 1 < times.size() ? key + 1 : key - 1;
    const float mid = 0.5f * (times[key] + times[next]);
    const glm::vec3 between = posed(mid, 0);
    const glm::vec3 want =
        expected(0.5f * (keys[2 * key] + keys[2 * next]), 0.5f * (keys[2 * key + 1] + keys[2 * next + 1]));
    EXPECT_TRUE(near(between, want)) << between.y << " vs " << want.y;
    EXPECT_FALSE(near(at_key, expected(0, 0))) << "the key moves the vertex";
    EXPECT_TRUE(near(posed(0.0, -1), expected(0, 0))) << "the rest weights are the mesh's zeros";
}

// Tangents morph with positions and normals (AnimatedMorphCube's TANGENT deltas are all zero, so
// a hand-written triangle): one target turns every tangent from +x towards +z by (-1, 0, 1) and
// lifts the vertices by 1; its weight goes 0 -> 1 -> 0 over keys 0, 1, 2 (LINEAR). At the key
// t = 1 the tangent is (0, 0, 1), mid-way (t = 0.5) (0.5, 0, 0.5), the sign in w (-1 as written)
// kept; at rest and at t = 0 the tangent is the base (1, 0, 0).
TEST(GltfModelTest, MorphTargetsMoveTangents) {
    std::vector<unsigned char> b;
    append<float>(b, {0, 0, 0, 1, 0, 0, 0, 1, 0});             // 0: positions
    append<float>(b, {0, 0, 1, 0, 0, 1, 0, 0, 1});             // 36: normals
    append<float>(b, {1, 0, 0, -1, 1, 0, 0, -1, 1, 0, 0, -1}); // 72: tangents
    append<float>(b, {0, 1, 0, 0, 1, 0, 0, 1, 0});             // 120: target POSITION
    append<float>(b, {-1, 0, 1, -1, 0, 1, -1, 0, 1});          // 156: target TANGENT
    append<float>(b, {0, 1, 2});                               // 192: key times
    append<float>(b, {0, 1, 0});                               // 204: weights
    const std::string text = R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
      "buffers": [{"byteLength": 216, "uri": "data:application/octet-stream;base64,)" +
                             base64(b) + R"("}],
      "bufferViews": [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 36},
                      {"buffer": 0, "byteOffset": 72, "byteLength": 48}, {"buffer": 0, "byteOffset": 120, "byteLength": 36},
                      {"buffer": 0, "byteOffset": 156, "byteLength": 36}, {"buffer": 0, "byteOffset": 192, "byteLength": 12},
                      {"buffer": 0, "byteOffset": 204, "byteLength": 12}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
                    {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"},
                    {"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC4"},
                    {"bufferView": 3, "componentType": 5126, "count": 3, "type": "VEC3"},
                    {"bufferView": 4, "componentType": 5126, "count": 3, "type": "VEC3"},
                    {"bufferView": 5, "componentType": 5126, "count": 3, "type": "SCALAR"},
                    {"bufferView": 6, "componentType": 5126, "count": 3, "type": "SCALAR"}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TANGENT": 2},
                                  "targets": [{"POSITION": 3, "TANGENT": 4}]}]}],
      "animations": [{"channels": [{"sampler": 0, "target": {"node": 0, "path": "weights"}}],
                      "samplers": [{"input": 5, "output": 6}]}]})";
    const Model m = load_model("tangents.gltf", std::vector<unsigned char>(text.begin(), text.end()), {}, {}, {});
    ASSERT_EQ(m.morphs.size(), 1u);
    auto at = [&](double t, int animation) {
        std::vector<Vertex> out;
        const auto weights = pose_weights(m, animation, t);
        skin_vertices(m, pose_nodes(m, animation, t), out, &weights);
        return out;
    };
    auto near = [](const float *a, glm::vec4 b) { return glm::length(glm::make_vec4(a) - b) < 1e-6f; };
    for (int v = 0; v < 3; ++v) {
        const auto key = at(1.0, 0), mid = at(0.5, 0), start = at(0.0, 0), rest = at(0.0, -1);
        EXPECT_TRUE(near(key[size_t(v)].tangent, {0, 0, 1, -1})) << v;
        EXPECT_TRUE(near(mid[size_t(v)].tangent, {0.5f, 0, 0.5f, -1})) << v;
        EXPECT_TRUE(near(start[size_t(v)].tangent, {1, 0, 0, -1})) << v;
        EXPECT_TRUE(near(rest[size_t(v)].tangent, {1, 0, 0, -1})) << v;
        EXPECT_FLOAT_EQ(key[size_t(v)].position[1], m.vertices[size_t(v)].position[1] + 1.0f) << v;
        EXPECT_FLOAT_EQ(mid[size_t(v)].position[1], m.vertices[size_t(v)].position[1] + 0.5f) << v;
    }
}

// glTF's material model: NormalTangentMirrorTest's one material reads metallic-roughness and
// occlusion from image 0 and normals from image 1 (both data, linear) and its base colour from
// image 2 (sRGB); the spheres' emissive material is emissiveFactor times
// KHR_materials_emissive_strength; the factors default as glTF says (metallic 1, roughness 1);
// values outside glTF's ranges are refused naming the material.
TEST(GltfModelTest, MetallicRoughnessMaterials) {
    const Model mirror =
        load_file(external() / "gltf-samples-2/NormalTangentMirrorTest/glTF-Binary/NormalTangentMirrorTest.glb");
    ASSERT_EQ(mirror.materials.size(), 1u);
    const Material &m = mirror.materials[0];
    EXPECT_EQ(m.metallic_roughness.texture, 0);
    EXPECT_EQ(m.occlusion.texture, 0);
    EXPECT_EQ(m.normal.texture, 1);
    EXPECT_EQ(m.texture, 2);
    EXPECT_EQ(m.metallic, 1.0f);
    EXPECT_EQ(m.roughness, 1.0f);
    EXPECT_EQ(m.normal_scale, 1.0f);
    EXPECT_EQ(m.occlusion_strength, 1.0f);
    EXPECT_TRUE(mirror.textures[0].linear && !mirror.textures[0].srgb);
    EXPECT_TRUE(mirror.textures[1].linear && !mirror.textures[1].srgb);
    EXPECT_TRUE(mirror.textures[2].srgb && !mirror.textures[2].linear);
    EXPECT_EQ(m.emissive, glm::vec3(0.0f));

    const Model spheres = load_file(external() / "spheres/spheres.gltf");
    ASSERT_EQ(spheres.materials.size(), 17u);
    EXPECT_NEAR(spheres.materials[5].metallic, 1.0f / 3.0f, 1e-6f);
    EXPECT_NEAR(spheres.materials[5].roughness, 0.4f, 1e-6f);
    const glm::vec3 emissive = spheres.materials[16].emissive;
    EXPECT_NEAR(emissive.r, 2.0f, 1e-6f);
    EXPECT_NEAR(emissive.g, 0.7f, 1e-6f);
    EXPECT_NEAR(emissive.b, 0.2f, 1e-6f);

    const auto doc = nlohmann::json::parse(read_bytes(external() / "spheres/spheres.gltf"));
    auto refused = [&](const std::function<void(nlohmann::json &)> &change) {
        nlohmann::json d = doc;
        change(d);
        return refusal(d.dump());
    };
    EXPECT_EQ(refused([](nlohmann::json &d) { d["materials"][3]["pbrMetallicRoughness"]["metallicFactor"] = 2; }),
              "test.gltf: material 3: metallicFactor is 2.000000, not a number in 0.000000..1.000000");
    EXPECT_EQ(refused([](nlohmann::json &d) {
                  d["materials"][16]["extensions"]["KHR_materials_emissive_strength"]["emissiveStrength"] = -1;
              }),
              "test.gltf: material 16: KHR_materials_emissive_strength emissiveStrength is -1.000000, not a number in "
              "0.000000..inf");
    EXPECT_EQ(refused([](nlohmann::json &d) { d["extensionsRequired"] = {"KHR_materials_emissive_strength"}; }), "")
        << "a supported extension may be required";
}

// Generated tangents: a quad facing +z with u along +x and v along -y (the image's rows run
// down, as glTF's v does) has tangent +x and sign +1; mirrored (u along -x) tangent -x and sign
// -1, so the bitangent cross(n, t) w is +y, up the image, both times. NormalTangentMirrorTest supplies MikkTSpace
// tangents over mirrored UVs: generated from its UVs they agree in sign at nearly every vertex and in direction within
// a few degrees (the methods differ in weighting; README).
TEST(GltfModelTest, GeneratedTangentsFollowTheUvs) {
    for (float mirror : {1.0f, -1.0f}) {
        std::vector<Vertex> v(4);
        const float xy[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        for (int i = 0; i < 4; ++i) {
            v[size_t(i)].position[0] = xy[i][0], v[size_t(i)].position[1] = xy[i][1];
            v[size_t(i)].normal[2] = 1.0f;
            v[size_t(i)].uv[0] = mirror > 0 ? xy[i][0] : 1.0f - xy[i][0], v[size_t(i)].uv[1] = 1.0f - xy[i][1];
        }
        const uint32_t tris[6] = {0, 1, 2, 0, 2, 3};
        generate_tangents(v, 0, 4, tris, 6, 0);
        for (const Vertex &x : v) {
            EXPECT_NEAR(x.tangent[0], mirror, 1e-6f);
            EXPECT_NEAR(x.tangent[1], 0.0f, 1e-6f);
            EXPECT_EQ(x.tangent[3], mirror);
        }
    }
    // Degenerate UVs (all 0): a unit tangent perpendicular to the normal, sign +1.
    std::vector<Vertex> flat(3);
    for (auto &x : flat) x.normal[1] = 1.0f;
    flat[1].position[0] = 1.0f, flat[2].position[2] = 1.0f;
    const uint32_t tri[3] = {0, 1, 2};
    generate_tangents(flat, 0, 3, tri, 3, 0);
    for (const Vertex &x : flat) {
        EXPECT_NEAR(glm::length(glm::make_vec3(x.tangent)), 1.0f, 1e-6f);
        EXPECT_NEAR(x.tangent[1], 0.0f, 1e-6f);
        EXPECT_EQ(x.tangent[3], 1.0f);
    }

    const Model m =
        load_file(external() / "gltf-samples-2/NormalTangentMirrorTest/glTF-Binary/NormalTangentMirrorTest.glb");
    std::vector<Vertex> generated = m.vertices;
    size_t same_sign = 0, close = 0, total = 0;
    for (const Primitive &p : m.primitives) {
        const Material &mat = m.materials[size_t(p.material)];
        ASSERT_GE(mat.normal.texture, 0);
        generate_tangents(generated, p.first_vertex, p.vertex_count, m.indices.data() + p.first_index, p.index_count,
                          mat.normal.tex_coord);
        for (uint32_t i = p.first_vertex; i < p.first_vertex + p.vertex_count; ++i, ++total) {
            ASSERT_NE(m.vertices[i].tangent[3], 0.0f) << "the file supplies its tangents";
            same_sign += generated[i].tangent[3] == m.vertices[i].tangent[3];
            close += glm::dot(glm::normalize(glm::make_vec3(generated[i].tangent)),
                              glm::normalize(glm::make_vec3(m.vertices[i].tangent))) > std::cos(glm::radians(10.0f));
        }
    }
    std::printf("NormalTangentMirrorTest: %zu vertices, sign agrees at %zu, direction within 10 degrees at %zu\n",
                total, same_sign, close);
    EXPECT_GE(double(same_sign), 0.99 * double(total));
    EXPECT_GE(double(close), 0.95 * double(total));
}

// The fuzzer's seeds (plugins/models/fuzz/seeds) reach the image decoder: each loads with its
// JPEG or PNG texture decoded.
TEST(GltfModelTest, FuzzerImageSeedsDecode) {
    const fs::path seeds = fs::path(ATOLL_SOURCE_DIR) / "plugins/models/fuzz/seeds";
    for (const char *name :
         {"embedded_jpeg_uri.gltf", "embedded_jpeg_view.glb", "embedded_png_uri.gltf", "embedded_png_view.glb"}) {
        const Model m = load_file(seeds / name);
        ASSERT_EQ(m.textures.size(), 1u) << name;
        EXPECT_EQ(m.textures[0].width, std::string(name).find("png") != std::string::npos ? 4u : 1000u) << name;
    }
}

// Samplers as the file says, the spec's defaults when absent (REPEAT, linear, mipmapped), values
// outside glTF's refused by name; the texture transform's matrix and texCoord; a required
// extension this loader lacks refused by name, KHR_texture_transform accepted.
TEST(GltfModelTest, SamplersTextureInfoAndRequiredExtensions) {
    const Model seeds = load_file(fs::path(ATOLL_SOURCE_DIR) / "plugins/models/fuzz/seeds/embedded_png_uri.gltf");
    ASSERT_EQ(seeds.materials.size(), 1u);
    const Material &plain = seeds.materials[0];
    EXPECT_EQ(plain.sampler, -1);
    EXPECT_FALSE(plain.double_sided);
    EXPECT_EQ(plain.uv_transform, glm::mat3(1.0f));
    const Sampler defaults;
    EXPECT_EQ(defaults.wrap_s, 0x2901);
    EXPECT_EQ(defaults.min_filter, 0x2703);

    const fs::path tt = fs::path(ATOLL_SOURCE_DIR) / "plugins/models/tests/data/texture_transform.gltf";
    const Model m = load_file(tt);
    ASSERT_EQ(m.samplers.size(), 1u);
    EXPECT_EQ(m.samplers[0].min_filter, 9728);
    EXPECT_EQ(m.samplers[0].wrap_t, 33071);
    ASSERT_EQ(m.materials.size(), 4u);
    EXPECT_EQ(m.materials[2].tex_coord, 1);
    // offset (0.5, 0), rotation pi/2, scale 0.5: uv (1, 0) goes to (0.5, 0.5).
    const glm::vec3 p = m.materials[1].uv_transform * glm::vec3(1, 0, 1);
    EXPECT_NEAR(p.x, 0.5f, 1e-6f);
    EXPECT_NEAR(p.y, 0.5f, 1e-6f);

    auto text_of = [](const fs::path &f) {
        std::ifstream in(f);
        return std::string{std::istreambuf_iterator<char>(in), {}};
    };
    std::string bad = text_of(tt);
    bad.replace(bad.find("\"wrapS\": 33071"), 14, "\"wrapS\": 12345");
    EXPECT_NE(refusal(bad).find("test.gltf: sampler 0: wrapS 12345 is not a glTF value for it"), std::string::npos)
        << refusal(bad);
    std::string unknown = text_of(tt);
    unknown.replace(unknown.find("\"extensionsRequired\": ["), 23, "\"extensionsRequired\": [\"EXT_unknown\", ");
    EXPECT_NE(
        refusal(unknown).find("test.gltf: requires the extension EXT_unknown, which this loader does not implement"),
        std::string::npos)
        << refusal(unknown);
}

// KHR_mesh_quantization: the quantized BoxTextured (tests/data/make_quantized.py) has the
// original's bounds (within a quantization step) once its node scale is applied; without the
// extension in extensionsRequired its integer attributes are refused by name.
TEST(GltfModelTest, QuantizedAttributesNeedTheExtension) {
    const fs::path q = fs::path(ATOLL_SOURCE_DIR) / "plugins/models/tests/data/BoxTextured_quantized.gltf";
    const Model quantized = load_file(q),
                original = load_file(fs::path(ATOLL_SOURCE_DIR) / "scenes/models/BoxTextured/BoxTextured.gltf");
    glm::vec3 qlo, qhi, lo, hi;
    ASSERT_TRUE(model_bounds(quantized, pose_nodes(quantized, -1, 0), quantized.vertices, qlo, qhi));
    ASSERT_TRUE(model_bounds(original, pose_nodes(original, -1, 0), original.vertices, lo, hi));
    EXPECT_LT(glm::length(qlo - lo) + glm::length(qhi - hi), 1e-4f);
    std::ifstream in(q);
    std::string text{std::istreambuf_iterator<char>(in), {}};
    text.replace(text.find("\"KHR_mesh_quantization\",", text.find("extensionsRequired")), 24, "");
    EXPECT_NE(
        refusal(text).find(
            "POSITION: accessor 0 has integer componentType 5122, which needs the extension KHR_mesh_quantization"),
        std::string::npos)
        << refusal(text);
}

// Skinned and morphed together, in the spec's order: the morph target first, then the joints.
// One triangle, every vertex bound to one joint turned 90 degrees about z, with one target
// moving it by (1, 0, 0) at the mesh's weight 0.5: vertex 0 at the origin ends at R (0.5, 0, 0)
// = (0, 0.5, 0); skinned first and morphed after it would end at (0.5, 0, 0).
TEST(GltfModelTest, SkinnedAndMorphedTogether) {
    std::vector<unsigned char> b;
    append<float>(b, {0, 0, 0, 1, 0, 0, 0, 1, 0});                      // 36: positions
    append<uint8_t>(b, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0});           // 12: JOINTS_0
    append<float>(b, {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0});             // 48: WEIGHTS_0
    append<float>(b, {1, 0, 0, 1, 0, 0, 1, 0, 0});                      // 36: target 0 POSITION
    append<float>(b, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}); // 64: identity inverse bind
    const std::string text = std::string(R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0, 1]}],
      "nodes": [{"mesh": 0, "skin": 0}, {"rotation": [0, 0, 0.70710678, 0.70710678]}], "skins": [{"joints": [1], "inverseBindMatrices": 4}],
      "buffers": [{"byteLength": 196, "uri": "data:application/octet-stream;base64,)") +
                             base64(b) + R"("}],
      "bufferViews": [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 12},
                      {"buffer": 0, "byteOffset": 48, "byteLength": 48}, {"buffer": 0, "byteOffset": 96, "byteLength": 36},
                      {"buffer": 0, "byteOffset": 132, "byteLength": 64}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
                    {"bufferView": 1, "componentType": 5121, "count": 3, "type": "VEC4"},
                    {"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC4"},
                    {"bufferView": 3, "componentType": 5126, "count": 3, "type": "VEC3"},
                    {"bufferView": 4, "componentType": 5126, "count": 1, "type": "MAT4"}],
      "meshes": [{"weights": [0.5], "primitives": [{"attributes": {"POSITION": 0, "JOINTS_0": 1, "WEIGHTS_0": 2}, "targets": [{"POSITION": 3}]}]}]})";
    const Model m = load_model("skinmorph.gltf", std::vector<unsigned char>(text.begin(), text.end()), {}, {}, {});
    ASSERT_EQ(m.morphs.size(), 1u);
    ASSERT_FALSE(m.skinning.empty());
    std::vector<Vertex> out;
    skin_vertices(m, pose_nodes(m, -1, 0), out);
    EXPECT_NEAR(out[0].position[0], 0.0f, 1e-6f);
    EXPECT_NEAR(out[0].position[1], 0.5f, 1e-6f);
    EXPECT_NEAR(out[1].position[0], 0.0f, 1e-6f); // (1, 0, 0) + (0.5, 0, 0) turned: (0, 1.5, 0)
    EXPECT_NEAR(out[1].position[1], 1.5f, 1e-6f);
}

namespace {
std::vector<unsigned char> unbase64(const std::string &in) {
    static const std::string k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::vector<unsigned char> out;
    uint32_t n = 0;
    int bits = 0;
    for (char c : in) {
        const size_t v = k.find(c);
        if (v == std::string::npos) break; // '=' padding
        n = (n << 6) | uint32_t(v), bits += 6;
        if (bits >= 8) out.push_back(uint8_t(n >> (bits - 8))), bits -= 8;
    }
    return out;
}

// The Draco copy of BoxTextured (tests/data/make_draco.py) as JSON, and its text with the
// payload (buffer 0, all of bufferView 0) replaced by `payload`.
nlohmann::json draco_copy() {
    return nlohmann::json::parse(
        read_bytes(fs::path(ATOLL_SOURCE_DIR) / "plugins/models/tests/data/BoxTextured_draco.gltf"));
}
std::vector<unsigned char> draco_payload(const nlohmann::json &doc) {
    const std::string uri = doc["buffers"][0]["uri"];
    return unbase64(uri.substr(uri.find(',') + 1));
}
std::string with_payload(nlohmann::json doc, const std::vector<unsigned char> &payload) {
    doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(payload);
    doc["buffers"][0]["byteLength"] = payload.size();
    doc["bufferViews"][0]["byteLength"] = payload.size();
    return doc.dump();
}
} // namespace

// KHR_draco_mesh_compression: the Draco copy decodes to BoxTextured's vertices and triangles
// within a quantization step (14 bits over the box's 1 unit and the uvs' range of 6, normals 10);
// damaged payloads and payloads that disagree with the accessors are refused by name.
TEST(GltfModelTest, DracoCopyDecodesLikeTheOriginal) {
    const Model draco = load_file(fs::path(ATOLL_SOURCE_DIR) / "plugins/models/tests/data/BoxTextured_draco.gltf");
    const Model original = load_file(fs::path(ATOLL_SOURCE_DIR) / "scenes/models/BoxTextured/BoxTextured.gltf");
    ASSERT_EQ(draco.vertices.size(), original.vertices.size());
    ASSERT_EQ(draco.indices.size(), original.indices.size());
    // Draco reorders vertices: every original triangle has a decoded one within the step.
    auto near = [](const Vertex &a, const Vertex &b) {
        for (int c = 0; c < 3; ++c)
            if (std::abs(a.position[c] - b.position[c]) > 1.0f / 16383 || std::abs(a.normal[c] - b.normal[c]) > 0.005f)
                return false;
        return std::abs(a.uv[0] - b.uv[0]) <= 6.0f / 16383 && std::abs(a.uv[1] - b.uv[1]) <= 6.0f / 16383;
    };
    for (size_t t = 0; t < original.indices.size(); t += 3) {
        bool found = false;
        for (size_t u = 0; u < draco.indices.size() && !found; u += 3)
            for (int r = 0; r < 3 && !found; ++r)
                found = near(original.vertices[original.indices[t]], draco.vertices[draco.indices[u + size_t(r)]]) &&
                        near(original.vertices[original.indices[t + 1]],
                             draco.vertices[draco.indices[u + size_t(r + 1) % 3]]) &&
                        near(original.vertices[original.indices[t + 2]],
                             draco.vertices[draco.indices[u + size_t(r + 2) % 3]]);
        EXPECT_TRUE(found) << "original triangle " << t / 3 << " is not in the decoded mesh";
    }

    const nlohmann::json doc = draco_copy();
    const std::vector<unsigned char> payload = draco_payload(doc);
    const std::string at = "test.gltf: mesh 0 primitive 0 KHR_draco_mesh_compression: ";
    const std::vector<unsigned char> truncated(payload.begin(), payload.begin() + std::ptrdiff_t(payload.size() / 2));
    EXPECT_EQ(refusal(with_payload(doc, truncated))
                  .rfind(at + "the payload in bufferView 0 (" + std::to_string(truncated.size()) +
                             " bytes) does not decode: ",
                         0),
              0u)
        << refusal(with_payload(doc, truncated));
    std::vector<unsigned char> version = payload;
    version[5] = 9; // the format's major version
    EXPECT_EQ(refusal(with_payload(doc, version)).rfind(at + "the payload in bufferView 0", 0), 0u)
        << refusal(with_payload(doc, version));
    // Bytes damaged in the middle of the connectivity and attribute data: refused, whichever
    // check sees it first (the decoder, the counts, an index past the vertices).
    for (size_t from : {payload.size() / 4, payload.size() / 2, payload.size() * 3 / 4}) {
        std::vector<unsigned char> damaged = payload;
        for (size_t i = from; i < from + 16 && i < damaged.size(); ++i) damaged[i] = uint8_t(damaged[i] ^ 0xa5);
        const std::string why = refusal(with_payload(doc, damaged));
        EXPECT_EQ(why.rfind(at, 0), 0u) << "bytes " << from << "..: " << why;
    }
    nlohmann::json count = doc;
    count["accessors"][1]["count"] = 25;
    EXPECT_EQ(refusal(count.dump()),
              at + "attribute POSITION: accessor 1 has 25 elements but the payload decodes 24 points");
    nlohmann::json id = doc;
    id["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["attributes"]["NORMAL"] = 7;
    EXPECT_EQ(refusal(id.dump()), at + "attribute NORMAL: the payload has no attribute with id 7");
    Limits few;
    few.max_vertices = 20;
    EXPECT_EQ(refusal(doc.dump(), few)
                  .rfind(at + "the model's Draco primitives have more than 20 vertices (max_vertices)", 0),
              0u)
        << refusal(doc.dump(), few);

    // Crafted payloads: a 17-byte sequential mesh header declaring 2^28 - 1 points or triangles
    // (what libdraco sizes its buffers by) is refused from its header, before libdraco sees it; so are a header cut
    // short, another bitstream version and counts that disagree with the indices accessor.
    auto crafted = [&](uint32_t faces, uint32_t points) {
        std::vector<unsigned char> b = {'D', 'R', 'A', 'C', 'O', 2, 2, 1, 0, 0, 0};
        for (uint32_t v : {faces, points}) {
            for (; v >= 0x80; v >>= 7) b.push_back(uint8_t(0x80 | (v & 0x7f)));
            b.push_back(uint8_t(v));
        }
        b.push_back(1); // uncompressed indices follow (they do not)
        return b;
    };
    auto payload_at = [&](const std::vector<unsigned char> &b) {
        return at + "the payload in bufferView 0 (" + std::to_string(b.size()) + " bytes) ";
    };
    const auto many_points = crafted(12, (1u << 28) - 1), many_faces = crafted((1u << 28) - 1, 24),
               other_faces = crafted(13, 24);
    EXPECT_EQ(refusal(with_payload(doc, many_points)),
              payload_at(many_points) +
                  "declares 268435455 points, which takes the model's Draco primitives over 1048576 vertices "
                  "(max_vertices)");
    EXPECT_EQ(refusal(with_payload(doc, many_faces)),
              payload_at(many_faces) +
                  "declares 268435455 triangles, whose indices are over max_file_bytes (67108864)");
    EXPECT_EQ(refusal(with_payload(doc, other_faces)),
              payload_at(other_faces) + "declares 13 triangles but the indices accessor 0 has 36 elements");
    std::vector<unsigned char> cut = many_points;
    cut.resize(13);
    EXPECT_EQ(refusal(with_payload(doc, cut)), payload_at(cut) + "ends inside its Draco header");
    std::vector<unsigned char> older = payload;
    older[6] = 1;
    EXPECT_EQ(refusal(with_payload(doc, older)),
              at + "the payload in bufferView 0 (" + std::to_string(payload.size()) +
                  " bytes) has Draco bitstream version 2.1 (KHR_draco_mesh_compression payloads are version 2.2)");
}

// Sparse accessors (tests/data/gltf/sparse/make_sparse.py says what each holds): dense data with
// UNSIGNED_SHORT-indexed replacements, zeros (no bufferView) with UNSIGNED_INT- and
// UNSIGNED_BYTE-indexed values, the last a morph target. Malformed sparse data is refused naming
// the accessor and the defect: indices out of order (sparse_unordered.gltf), past the count, of a
// non-integer type, running past their view; a count over the accessor's; a byte limit.
TEST(GltfModelTest, SparseAccessors) {
    const fs::path dir = external() / "sparse";
    const Model m = load_file(dir / "sparse.gltf");
    // No NORMAL: flat normals, the drawn vertices are glTF vertices 0 1 2 0 2 3.
    ASSERT_EQ(m.vertices.size(), 6u);
    const glm::vec3 positions[] = {{0, 0, 0}, {2, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 0}, {0, 2, 0}};
    const glm::vec2 uvs[] = {{0.25f, 0.5f}, {0, 0}, {1, 1}, {0.25f, 0.5f}, {1, 1}, {0, 0}};
    std::vector<Vertex> posed;
    skin_vertices(m, pose_nodes(m, -1, 0.0), posed);
    for (size_t v = 0; v < 6; ++v) {
        EXPECT_EQ(glm::make_vec3(m.vertices[v].position), positions[v]) << v;
        EXPECT_EQ(glm::make_vec2(m.vertices[v].uv), uvs[v]) << v;
        const float lift = (v == 2 || v == 4) ? 1.0f : 0.0f; // the morph target's one delta, weight 1
        EXPECT_EQ(glm::make_vec3(posed[v].position), positions[v] + glm::vec3(0, 0, lift)) << v;
    }

    const std::string at = "mesh 0 primitive 0 POSITION: accessor 0 sparse";
    const auto unordered = read_bytes(dir / "sparse_unordered.gltf");
    EXPECT_EQ(refusal(std::string(unordered.begin(), unordered.end())),
              "test.gltf: " + at + " indices: element 1 is 1 after 3; sparse indices must be strictly increasing");
    const auto doc = nlohmann::json::parse(read_bytes(dir / "sparse.gltf"));
    auto refused = [&](const std::function<void(nlohmann::json &)> &change, const Limits &limits = {}) {
        nlohmann::json d = doc;
        change(d);
        return refusal(d.dump(), limits);
    };
    EXPECT_EQ(refused([](nlohmann::json &d) { d["accessors"][0]["sparse"]["count"] = 5; }),
              "test.gltf: " + at + ": count 5 is not in 1..4 (the accessor's count)");
    EXPECT_EQ(refused([](nlohmann::json &d) { d["accessors"][0]["sparse"]["indices"]["componentType"] = 5126; }),
              "test.gltf: " + at + ": indices componentType 5126 is not UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
    EXPECT_EQ(refused([](nlohmann::json &d) { d["accessors"][0]["sparse"]["indices"]["byteOffset"] = 2; }),
              "test.gltf: " + at + " indices: 2 elements of 2 bytes from byte 2 run past bufferView 2 of 4 bytes");
    EXPECT_EQ(refused([](nlohmann::json &d) { d["accessors"][0]["sparse"]["values"]["bufferView"] = 5; }),
              "test.gltf: " + at + " values: 2 elements of 12 bytes from byte 0 run past bufferView 5 of 12 bytes");
    EXPECT_EQ(refused([](nlohmann::json &d) { d["accessors"][0]["sparse"]["indices"]["bufferView"] = 9; }),
              "test.gltf: " + at + " indices: bufferView 9 does not exist (8 buffer views)");
    // Index 3 rewritten as 4 (the u16 at byte 62 of the buffer).
    EXPECT_EQ(refused([](nlohmann::json &d) {
                  const std::string uri = d["buffers"][0]["uri"];
                  auto bytes = unbase64(uri.substr(uri.find(',') + 1));
                  bytes[62] = 4;
                  d["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(bytes);
              }),
              "test.gltf: " + at + " indices: element 1 is 4, past the accessor's 4 elements");
    Limits small;
    small.max_file_bytes = 4000; // over the file's 2,197 bytes, under 1000 uvs' 8,000
    EXPECT_EQ(refused([](nlohmann::json &d) { d["accessors"][2]["count"] = 1000; }, small),
              "test.gltf: mesh 0 primitive 0 TEXCOORD_0: accessor 2 sparse: 1000 elements of 8 bytes are over "
              "max_file_bytes (4000)");
}

// EXT_meshopt_compression: the meshopt copy of BoxTextured (tests/data/make_meshopt.cpp:
// EXPONENTIAL positions, OCTAHEDRAL normals, plain uvs, TRIANGLES indices) decodes to the
// original's vertices in the original's order and its triangles (meshopt's codecs are lossless; the filters'
// 24-bit mantissas and 16-bit normals are exact to 1e-4 here); damaged streams, a filter on
// index data, a view left in the fallback buffer and decoded views over max_file_bytes are
// refused by name.
TEST(GltfModelTest, MeshoptCopyDecodesLikeTheOriginal) {
    const fs::path file = fs::path(ATOLL_SOURCE_DIR) / "plugins/models/tests/data/BoxTextured_meshopt.gltf";
    const Model meshopt = load_file(file);
    const Model original = load_file(fs::path(ATOLL_SOURCE_DIR) / "scenes/models/BoxTextured/BoxTextured.gltf");
    ASSERT_EQ(meshopt.vertices.size(), original.vertices.size());
    ASSERT_EQ(meshopt.indices.size(), original.indices.size());
    // The index codec may rotate a triangle's vertices (keeping its winding).
    for (size_t t = 0; t < original.indices.size(); t += 3) {
        bool same = false;
        for (size_t r = 0; r < 3; ++r)
            same = same || (meshopt.indices[t + r] == original.indices[t] &&
                            meshopt.indices[t + (r + 1) % 3] == original.indices[t + 1] &&
                            meshopt.indices[t + (r + 2) % 3] == original.indices[t + 2]);
        EXPECT_TRUE(same) << "triangle " << t / 3;
    }
    for (size_t i = 0; i < original.vertices.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(meshopt.vertices[i].position[c], original.vertices[i].position[c], 1e-6f) << "vertex " << i;
            EXPECT_NEAR(meshopt.vertices[i].normal[c], original.vertices[i].normal[c], 1e-4f) << "vertex " << i;
            if (c < 2) {
                EXPECT_EQ(meshopt.vertices[i].uv[c], original.vertices[i].uv[c]) << "vertex " << i;
            }
        }

    const nlohmann::json doc = nlohmann::json::parse(read_bytes(file));
    auto with_stream = [&](size_t view, const std::function<void(std::vector<unsigned char> &)> &change) {
        nlohmann::json d = doc;
        std::vector<unsigned char> data = draco_payload(d); // buffer 0's bytes
        auto &ext = d["bufferViews"][view]["extensions"]["EXT_meshopt_compression"];
        std::vector<unsigned char> stream(data.begin() + ext["byteOffset"].get<std::ptrdiff_t>(),
                                          data.begin() + ext["byteOffset"].get<std::ptrdiff_t>() +
                                              ext["byteLength"].get<std::ptrdiff_t>());
        change(stream);
        std::copy(stream.begin(), stream.begin() + std::min(stream.size(), ext["byteLength"].get<size_t>()),
                  data.begin() + ext["byteOffset"].get<std::ptrdiff_t>());
        ext["byteLength"] = stream.size();
        d["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(data);
        return d.dump();
    };
    const std::string at = "test.gltf: bufferView ";
    for (size_t view : {0u, 1u, 2u, 3u}) {
        const std::string truncated = with_stream(view, [](std::vector<unsigned char> &s) { s.resize(s.size() / 2); });
        EXPECT_EQ(refusal(truncated).rfind(at + std::to_string(view) + " EXT_meshopt_compression: the ", 0), 0u)
            << refusal(truncated);
        EXPECT_NE(refusal(truncated).find(") does not decode (meshoptimizer error"), std::string::npos)
            << refusal(truncated);
        const std::string header = with_stream(view, [](std::vector<unsigned char> &s) { s[0] = 0x7f; });
        EXPECT_EQ(refusal(header).rfind(at + std::to_string(view) + " EXT_meshopt_compression: the ", 0), 0u)
            << refusal(header);
    }
    nlohmann::json filter = doc;
    filter["bufferViews"][3]["extensions"]["EXT_meshopt_compression"]["filter"] = "OCTAHEDRAL";
    EXPECT_EQ(refusal(filter.dump()),
              at + "3 EXT_meshopt_compression: filter OCTAHEDRAL does not apply to TRIANGLES data of byteStride 2");
    nlohmann::json plain = doc;
    plain["bufferViews"][2].erase("extensions");
    EXPECT_EQ(
        refusal(plain.dump()),
        at +
            "2 lies in buffer 1, a fallback buffer without data, but has no EXT_meshopt_compression to decode it from");
    nlohmann::json huge = doc; // 12 bytes a vertex: 67 MB decoded, over the default 64 MiB
    huge["bufferViews"][0]["extensions"]["EXT_meshopt_compression"]["count"] = 5600000;
    EXPECT_EQ(refusal(huge.dump()),
              at +
                  "0 EXT_meshopt_compression: the decoded views are over the limit of 67108864 bytes (max_file_bytes)");
}

// EXT_meshopt_compression's QUATERNION filter, on an animation's rotation keys (normalized SHORT,
// 12 bits a component), encoded here with meshoptimizer's own encoders.
TEST(GltfModelTest, MeshoptQuaternionFilterDecodesRotations) {
    const float keys[8] = {0, 0, 0, 1, 0, 0, 0.70710678f, 0.70710678f};
    unsigned char filtered[16];
    meshopt_encodeFilterQuat(filtered, 2, 8, 12, keys);
    std::vector<unsigned char> b;
    append<float>(b, {0.0f, 1.0f}); // the key times, plain
    std::vector<unsigned char> stream(meshopt_encodeVertexBufferBound(2, 8));
    stream.resize(meshopt_encodeVertexBuffer(stream.data(), stream.size(), filtered, 2, 8));
    b.insert(b.end(), stream.begin(), stream.end());
    const std::string text = R"({"asset": {"version": "2.0"}, "extensionsUsed": ["EXT_meshopt_compression"],
      "extensionsRequired": ["EXT_meshopt_compression"], "scenes": [{"nodes": [0]}], "nodes": [{}],
      "buffers": [{"byteLength": )" +
                             std::to_string(b.size()) + R"(, "uri": "data:application/octet-stream;base64,)" +
                             base64(b) + R"("},
                  {"byteLength": 16, "extensions": {"EXT_meshopt_compression": {"fallback": true}}}],
      "bufferViews": [{"buffer": 0, "byteLength": 8},
                      {"buffer": 1, "byteLength": 16, "extensions": {"EXT_meshopt_compression": {"buffer": 0, "byteOffset": 8,
                       "byteLength": )" +
                             std::to_string(stream.size()) +
                             R"(, "byteStride": 8, "count": 2, "mode": "ATTRIBUTES", "filter": "QUATERNION"}}}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]},
                    {"bufferView": 1, "componentType": 5122, "normalized": true, "count": 2, "type": "VEC4"}],
      "animations": [{"channels": [{"sampler": 0, "target": {"node": 0, "path": "rotation"}}], "samplers": [{"input": 0, "output": 1}]}]})";
    const Model m = load_model("quat.gltf", std::vector<unsigned char>(text.begin(), text.end()), {}, {}, {});
    ASSERT_EQ(m.animations.size(), 1u);
    ASSERT_EQ(m.animations[0].channels[0].values.size(), 8u);
    for (int e = 0; e < 8; ++e)
        EXPECT_NEAR(m.animations[0].channels[0].values[size_t(e)], keys[e], 1e-3f) << "component " << e;
}

// Both compressed copies as .glb files (their JSON in the JSON chunk, no BIN chunk): the JSON
// that tinygltf is given instead is written back into a valid container.
TEST(GltfModelTest, CompressedCopiesLoadAsGlb) {
    for (const char *name : {"BoxTextured_draco.gltf", "BoxTextured_meshopt.gltf"}) {
        const fs::path file = fs::path(ATOLL_SOURCE_DIR) / "plugins/models/tests/data" / name;
        std::vector<unsigned char> json = read_bytes(file);
        json.resize((json.size() + 3) / 4 * 4, ' ');
        std::vector<unsigned char> glb;
        append<uint32_t>(glb, {0x46546C67u, 2u, uint32_t(20 + json.size()), uint32_t(json.size()), 0x4E4F534Au});
        glb.insert(glb.end(), json.begin(), json.end());
        const Model m = load_model(std::string(name) + ".glb", glb, {}, {}, decode_image);
        EXPECT_EQ(m.vertices.size(), load_file(file).vertices.size()) << name;
        EXPECT_EQ(m.indices.size(), 36u) << name;
    }
}

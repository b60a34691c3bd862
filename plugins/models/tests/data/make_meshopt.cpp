// Writes BoxTextured_meshopt.gltf, an EXT_meshopt_compression copy of scenes/models/BoxTextured,
// with meshoptimizer's own encoders (Debian's libmeshoptimizer), as gltfpack lays such files
// out: the compressed streams in buffer 0, every view in buffer 1, a fallback buffer without
// data. Positions: EXPONENTIAL filter (24-bit mantissa, exact for the box), normals:
// OCTAHEDRAL filter as normalized 16-bit X/Y/Z (KHR_mesh_quantization), uvs: plain ATTRIBUTES,
// indices: TRIANGLES. Built as atoll-models-make-meshopt; run from this folder:
//   atoll-models-make-meshopt ../../../../scenes/models/BoxTextured/BoxTextured.gltf
// ModelsGLTest.MeshoptCopyDrawsLikeTheOriginal compares the two renders.
#include <meshoptimizer.h>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

namespace {
const std::string k_alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::vector<unsigned char> unbase64(const std::string &in) {
    std::vector<unsigned char> out;
    uint32_t n = 0;
    int bits = 0;
    for (char c : in) {
        const size_t v = k_alphabet.find(c);
        if (v == std::string::npos) break;
        n = (n << 6) | uint32_t(v), bits += 6;
        if (bits >= 8) out.push_back(uint8_t(n >> (bits - 8))), bits -= 8;
    }
    return out;
}

std::string base64(const std::vector<unsigned char> &in) {
    std::string out;
    for (size_t i = 0; i < in.size(); i += 3) {
        const uint32_t n = (uint32_t(in[i]) << 16) | (i + 1 < in.size() ? uint32_t(in[i + 1]) << 8 : 0) |
                           (i + 2 < in.size() ? in[i + 2] : 0);
        out += k_alphabet[(n >> 18) & 63], out += k_alphabet[(n >> 12) & 63];
        out += i + 1 < in.size() ? k_alphabet[(n >> 6) & 63] : '=';
        out += i + 2 < in.size() ? k_alphabet[n & 63] : '=';
    }
    return out;
}
} // namespace

int main(int argc, char **argv) {
    if (argc != 2) {
        std::cerr << "usage: atoll-models-make-meshopt BoxTextured.gltf (writes BoxTextured_meshopt.gltf here)\n";
        return 2;
    }
    std::ifstream in(argv[1]);
    nlohmann::json doc = nlohmann::json::parse(in);
    const std::string uri = doc["buffers"][0]["uri"];
    const std::vector<unsigned char> data = unbase64(uri.substr(uri.find(',') + 1));
    // An accessor's elements as floats (or the u16 indices).
    auto floats = [&](int index, int n) {
        const auto &a = doc["accessors"][index];
        const auto &v = doc["bufferViews"][a["bufferView"].get<int>()];
        const size_t stride = v.value("byteStride", size_t(n) * 4),
                     at = v.value("byteOffset", size_t(0)) + a.value("byteOffset", size_t(0));
        std::vector<float> out(a["count"].get<size_t>() * size_t(n));
        for (size_t i = 0; i < a["count"].get<size_t>(); ++i)
            std::memcpy(&out[i * size_t(n)], &data[at + i * stride], size_t(n) * 4);
        return out;
    };
    const auto &prim = doc["meshes"][0]["primitives"][0];
    const std::vector<float> pos = floats(prim["attributes"]["POSITION"], 3),
                             nor = floats(prim["attributes"]["NORMAL"], 3),
                             uv = floats(prim["attributes"]["TEXCOORD_0"], 2);
    const size_t n = pos.size() / 3;
    const auto &ia = doc["accessors"][prim["indices"].get<int>()];
    const size_t index_at = doc["bufferViews"][ia["bufferView"].get<int>()].value("byteOffset", size_t(0)) +
                            ia.value("byteOffset", size_t(0));
    std::vector<uint32_t> indices(ia["count"].get<size_t>());
    for (size_t i = 0; i < indices.size(); ++i) {
        uint16_t v;
        std::memcpy(&v, &data[index_at + i * 2], 2);
        indices[i] = v;
    }

    // The filtered vertex streams, as the decoder must give them back.
    std::vector<unsigned char> fpos(n * 12), fnor(n * 8), fuv(n * 8);
    meshopt_encodeFilterExp(fpos.data(), n, 12, 24, pos.data());
    std::vector<float> nor4(n * 4, 0.0f);
    for (size_t i = 0; i < n; ++i) std::memcpy(&nor4[i * 4], &nor[i * 3], 12);
    meshopt_encodeFilterOct(fnor.data(), n, 8, 16, nor4.data());
    std::memcpy(fuv.data(), uv.data(), fuv.size());

    std::vector<unsigned char> compressed;
    nlohmann::json views = nlohmann::json::array();
    size_t fallback = 0;
    auto stream = [&](const std::vector<unsigned char> &raw, size_t stride, size_t count, const char *mode,
                      const char *filter) {
        std::vector<unsigned char> enc;
        if (std::string(mode) == "ATTRIBUTES") {
            enc.resize(meshopt_encodeVertexBufferBound(count, stride));
            enc.resize(meshopt_encodeVertexBuffer(enc.data(), enc.size(), raw.data(), count, stride));
        } else {
            enc.resize(meshopt_encodeIndexBufferBound(count, n));
            enc.resize(meshopt_encodeIndexBuffer(enc.data(), enc.size(), indices.data(), count));
        }
        nlohmann::json ext = {{"buffer", 0},
                              {"byteOffset", compressed.size()},
                              {"byteLength", enc.size()},
                              {"byteStride", stride},
                              {"count", count},
                              {"mode", mode}};
        if (std::string(filter) != "NONE") ext["filter"] = filter;
        nlohmann::json view = {{"buffer", 1},
                               {"byteOffset", fallback},
                               {"byteLength", count * stride},
                               {"extensions", {{"EXT_meshopt_compression", ext}}}};
        if (std::string(mode) == "ATTRIBUTES") view["byteStride"] = stride;
        views.push_back(view);
        compressed.insert(compressed.end(), enc.begin(), enc.end());
        compressed.resize((compressed.size() + 3) / 4 * 4);
        fallback += (count * stride + 3) / 4 * 4;
    };
    stream(fpos, 12, n, "ATTRIBUTES", "EXPONENTIAL");
    stream(fnor, 8, n, "ATTRIBUTES", "OCTAHEDRAL");
    stream(fuv, 8, n, "ATTRIBUTES", "NONE");
    stream({}, 2, indices.size(), "TRIANGLES", "NONE"); // from `indices`

    doc["asset"]["generator"] =
        "plugins/models/tests/data/make_meshopt.cpp (meshoptimizer " + std::to_string(MESHOPTIMIZER_VERSION) + ")";
    doc["extensionsUsed"] = doc["extensionsRequired"] = {"EXT_meshopt_compression", "KHR_mesh_quantization"};
    doc["buffers"] = {
        {{"byteLength", compressed.size()}, {"uri", "data:application/octet-stream;base64," + base64(compressed)}},
        {{"byteLength", fallback}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}}};
    doc["bufferViews"] = views;
    doc["accessors"] = {
        {{"bufferView", 0},
         {"componentType", 5126},
         {"count", n},
         {"type", "VEC3"},
         {"min", doc["accessors"][prim["attributes"]["POSITION"].get<int>()]["min"]},
         {"max", doc["accessors"][prim["attributes"]["POSITION"].get<int>()]["max"]}},
        {{"bufferView", 1}, {"componentType", 5122}, {"normalized", true}, {"count", n}, {"type", "VEC3"}},
        {{"bufferView", 2}, {"componentType", 5126}, {"count", n}, {"type", "VEC2"}},
        {{"bufferView", 3}, {"componentType", 5123}, {"count", indices.size()}, {"type", "SCALAR"}}};
    doc["meshes"][0]["primitives"][0]["attributes"] = {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}};
    doc["meshes"][0]["primitives"][0]["indices"] = 3;
    std::ofstream("BoxTextured_meshopt.gltf") << doc.dump(1) << "\n";
    return 0;
}

// glTF loading: tinygltf parses, then every index, range and count it trusts is checked here
// before anything is copied (tinygltf 2.7.0 accepts indices past the vertex count, accessors
// past their buffer view, node cycles, non-finite positions and returns success with errors).
#include "gltf_model.hpp"
#include "gltf_compressed.hpp"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream> // tinygltf's writer needs it even without TINYGLTF_NO_FS's reader
#include <limits>
#include <map>
#include <sstream>

#define TINYGLTF_IMPLEMENTATION
#include "tiny_gltf_config.hpp"

namespace models {
namespace {

std::string str(uint64_t v) { return std::to_string(v); }

// Messages quote names and uris from the file, which may hold any bytes.
std::string printable(const std::string &s) {
    std::string out;
    for (unsigned char c : s) {
        if (c >= 0x20 && c <= 0x7e) out += char(c);
        else {
            char hex[5];
            std::snprintf(hex, sizeof hex, "\\x%02x", c);
            out += hex;
        }
    }
    return out;
}

// Everything tinygltf is asked to do from outside memory goes through here.
struct Context {
    const std::string *name;
    const Limits *limits;
    const ReadFile *read_file;
    std::vector<std::vector<unsigned char>> *embedded; // encoded bytes, kept by the image callback, by image index
    const tinygltf::Model *model;                      // being parsed: its buffers exist when images are decoded
    std::string failure;                               // the first refusal inside a callback
};

std::string strip_dot(const std::string &p) { return p.rfind("./", 0) == 0 ? p.substr(2) : p; }

bool fs_exists(const std::string &, void *) { return true; } // read_file reports a missing one
std::string fs_expand(const std::string &p, void *) { return p; }
bool fs_read(std::vector<unsigned char> *out, std::string *err, const std::string &path, void *user) {
    auto *c = static_cast<Context *>(user);
    try {
        // tinygltf hands over data URIs it cannot decode as if they were files.
        if (strip_dot(path).rfind("data:", 0) == 0)
            throw ModelError(
                "a buffer's data URI is not base64 application/octet-stream or application/gltf-buffer data");
        *out = (*c->read_file)(strip_dot(path), c->limits->max_file_bytes);
        return true;
    } catch (const std::exception &e) {
        if (c->failure.empty()) c->failure = e.what();
        if (err) *err += e.what();
        return false;
    }
}
bool fs_write(std::string *err, const std::string &, const std::vector<unsigned char> &, void *) {
    if (err) *err += "writing is not supported";
    return false;
}

// Embedded images (data URIs, buffer views): their encoded bytes are kept here and decoded,
// like external ones, through DecodeImage once a material uses them.
bool keep_image_data(tinygltf::Image *image, const int index, std::string *err, std::string *, int, int,
                     const unsigned char *bytes, int size, void *user) {
    auto *c = static_cast<Context *>(user);
    auto fail = [&](const std::string &why) {
        const std::string m = *c->name + ": image " + str(uint64_t(index)) + ": " + why;
        if (c->failure.empty()) c->failure = m;
        if (err) *err += m;
        return false;
    };
    // tinygltf hands over a buffer view's bytes without checking that the view lies inside its
    // buffer, and calls this before the loader's own bounds checks run.
    if (image->bufferView >= 0) {
        const auto &bv = c->model->bufferViews[size_t(image->bufferView)];
        const size_t have = c->model->buffers[size_t(bv.buffer)].data.size();
        if (bv.byteOffset > have || bv.byteLength > have - bv.byteOffset)
            return fail("bufferView " + std::to_string(image->bufferView) + " (bytes " + str(bv.byteOffset) + ".." +
                        str(uint64_t(bv.byteOffset) + bv.byteLength) + ") runs past buffer " +
                        std::to_string(bv.buffer) + " of " + str(have) + " bytes");
    }
    if (!bytes || size <= 0) return fail("the embedded image has no bytes");
    if (index < 0) return fail("has no index");
    if (size_t(index) >= c->embedded->size()) c->embedded->resize(size_t(index) + 1);
    (*c->embedded)[size_t(index)].assign(bytes, bytes + size);
    return true;
}

// GLB: the container header and chunk table are checked here, before tinygltf reads them.
void check_glb(const std::string &name, const std::vector<unsigned char> &b) {
    auto u32 = [&](size_t at) {
        uint32_t v;
        std::memcpy(&v, b.data() + at, 4);
        return v;
    };
    if (b.size() < 20)
        throw ModelError(name + ": GLB file of " + str(b.size()) +
                         " bytes is shorter than its 12-byte header and first chunk header");
    if (u32(4) != 2)
        throw ModelError(name + ": GLB container version " + str(u32(4)) +
                         " is not 2 (glTF 1.0 binary is not supported; convert the model to glTF 2.0)");
    if (u32(8) != b.size())
        throw ModelError(name + ": GLB header says " + str(u32(8)) + " bytes but the file has " + str(b.size()) +
                         "; the file is truncated or padded");
    size_t at = 12;
    for (int chunk = 0; at < b.size(); ++chunk) {
        if (b.size() - at < 8)
            throw ModelError(name + ": GLB chunk " + str(uint64_t(chunk)) + " header runs past the end of the file");
        const uint64_t length = u32(at), type = u32(at + 4);
        if (length > b.size() - at - 8)
            throw ModelError(name + ": GLB chunk " + str(uint64_t(chunk)) + " declares " + str(length) +
                             " bytes, past the end of the file");
        if (chunk == 0 && type != 0x4E4F534Au) throw ModelError(name + ": GLB chunk 0 is not the JSON chunk");
        if (chunk == 0 && length == 0) throw ModelError(name + ": GLB JSON chunk is empty");
        at += 8 + size_t(length);
    }
}

class Builder {
public:
    Builder(const std::string &name, const tinygltf::Model &g, const Limits &limits, Model &out)
        : name_(name), g_(g), limits_(limits), m_(out) {}

    void build() {
        check_asset();
        check_buffers();
        check_nodes();
        count_vertices();
        materials();
        meshes();
        skins();
        animations();
        draws();
    }

    std::vector<std::vector<unsigned char>> embedded; // encoded, by image index
    const ReadFile *read_file = nullptr;
    const DecodeImage *decode_image = nullptr;

private:
    [[noreturn]] void fail(const std::string &what) const { throw ModelError(name_ + ": " + what); }
    void warn(const std::string &what) { m_.warnings.push_back(name_ + ": " + what); }

    void check_asset() {
        const std::string &v = g_.asset.version;
        if (v.empty())
            fail("the file has no 'asset' object with a 'version' (required by glTF 2.0); add \"asset\": {\"version\": "
                 "\"2.0\"}");
        if (v.rfind("2.", 0) != 0)
            fail("asset.version is '" + v +
                 "'; only glTF 2.x is supported (convert glTF 1.0 models with a converter such as gltf-pipeline)");
        static const char *const supported[] = {"KHR_texture_transform", "KHR_mesh_quantization",
                                                "KHR_draco_mesh_compression", "EXT_meshopt_compression",
                                                "KHR_materials_emissive_strength"};
        quantized_ = std::find(g_.extensionsRequired.begin(), g_.extensionsRequired.end(), "KHR_mesh_quantization") !=
                     g_.extensionsRequired.end();
        for (const auto &e : g_.extensionsRequired)
            if (std::find_if(std::begin(supported), std::end(supported), [&](const char *s) { return e == s; }) ==
                std::end(supported))
                fail("requires the extension " + e +
                     ", which this loader does not implement; export the model without it");
    }

    void check_buffers() {
        for (size_t k = 0; k < g_.bufferViews.size(); ++k) {
            const auto &v = g_.bufferViews[k];
            const std::string at = "bufferView " + str(k);
            if (v.buffer < 0 || size_t(v.buffer) >= g_.buffers.size())
                fail(at + ": buffer " + std::to_string(v.buffer) + " does not exist");
            const size_t size = g_.buffers[size_t(v.buffer)].data.size();
            if (v.byteOffset > size || v.byteLength > size - v.byteOffset)
                fail(at + ": bytes " + str(v.byteOffset) + ".." + str(uint64_t(v.byteOffset) + v.byteLength) +
                     " run past buffer " + std::to_string(v.buffer) + " of " + str(size) + " bytes");
            if (v.byteStride != 0 && (v.byteStride < 4 || v.byteStride > 252 || v.byteStride % 4 != 0))
                fail(at + ": byteStride " + str(v.byteStride) + " is not a multiple of 4 in 4..252");
        }
    }

    // Each node has one parent, children exist, and no node is its own ancestor.
    void check_nodes() {
        const size_t n = g_.nodes.size();
        m_.nodes.resize(n);
        for (size_t k = 0; k < n; ++k) {
            const auto &src = g_.nodes[k];
            Node &d = m_.nodes[k];
            const std::string at = "node " + str(k);
            for (int c : src.children) {
                if (c < 0 || size_t(c) >= n)
                    fail(at + ": child " + std::to_string(c) + " does not exist (" + str(n) + " nodes)");
                if (m_.nodes[size_t(c)].parent >= 0 || size_t(c) == k)
                    fail(at + ": node " + std::to_string(c) +
                         " is its child but already has a parent (a node may have one parent; the hierarchy must be a "
                         "forest)");
                m_.nodes[size_t(c)].parent = int(k);
                d.children.push_back(c);
            }
            if (src.mesh >= 0 && size_t(src.mesh) >= g_.meshes.size())
                fail(at + ": mesh " + std::to_string(src.mesh) + " does not exist");
            if (src.skin >= 0 && size_t(src.skin) >= g_.skins.size())
                fail(at + ": skin " + std::to_string(src.skin) + " does not exist");
            d.mesh = src.mesh, d.skin = src.skin;
            if (src.matrix.size() == 16) {
                d.has_matrix = true;
                for (int e = 0; e < 16; ++e) glm::value_ptr(d.matrix)[e] = float(src.matrix[size_t(e)]);
            } else if (!src.matrix.empty()) fail(at + ": matrix has " + str(src.matrix.size()) + " numbers, not 16");
            auto vec = [&](const std::vector<double> &v, size_t count, const char *what, float *out) {
                if (v.empty()) return;
                if (v.size() != count) fail(at + ": " + what + " has " + str(v.size()) + " numbers, not " + str(count));
                for (size_t e = 0; e < count; ++e) out[e] = float(v[e]);
            };
            for (double w : src.weights) {
                if (!std::isfinite(w)) fail(at + ": weights has a non-finite number");
                d.weights.push_back(float(w));
            }
            vec(src.translation, 3, "translation", glm::value_ptr(d.translation));
            vec(src.scale, 3, "scale", glm::value_ptr(d.scale));
            if (!src.rotation.empty()) {
                float q[4];
                vec(src.rotation, 4, "rotation", q);
                d.rotation = glm::quat(q[3], q[0], q[1], q[2]);
            }
            const float *all[] = {glm::value_ptr(d.matrix), glm::value_ptr(d.translation), glm::value_ptr(d.scale),
                                  &d.rotation.x};
            const int sizes[] = {16, 3, 3, 4};
            for (int a = 0; a < 4; ++a)
                for (int e = 0; e < sizes[a]; ++e)
                    if (!std::isfinite(all[a][e])) fail(at + ": its transform has a non-finite number (NaN or Inf)");
        }
        // A cycle has no root, so walking up from any node must end within n steps.
        for (size_t k = 0; k < n; ++k) {
            int p = int(k);
            for (size_t steps = 0; p >= 0; ++steps) {
                if (steps > n)
                    fail("node " + str(k) + " is part of a cycle in the node hierarchy (a node is its own ancestor)");
                p = m_.nodes[size_t(p)].parent;
            }
        }
        int scene = g_.defaultScene >= 0 ? g_.defaultScene : 0;
        if (g_.scenes.empty()) {
            for (size_t k = 0; k < n; ++k)
                if (m_.nodes[k].parent < 0) m_.roots.push_back(int(k));
        } else {
            if (size_t(scene) >= g_.scenes.size())
                fail("scene " + std::to_string(scene) + " (the default scene) does not exist");
            for (int r : g_.scenes[size_t(scene)].nodes) {
                if (r < 0 || size_t(r) >= n)
                    fail("scene " + std::to_string(scene) + ": node " + std::to_string(r) + " does not exist");
                if (m_.nodes[size_t(r)].parent >= 0)
                    fail("scene " + std::to_string(scene) + ": node " + std::to_string(r) +
                         " is a root of the scene but has a parent");
                m_.roots.push_back(r);
            }
        }
    }

    // An accessor's elements lie inside its buffer view and buffer; returns a reader.
    struct View {
        const unsigned char *base = nullptr;
        size_t stride = 0, count = 0;
        int component = 0, components = 0;
        bool normalized = false;
    };
    static int type_components(int type) {
        switch (type) {
        case TINYGLTF_TYPE_SCALAR: return 1;
        case TINYGLTF_TYPE_VEC2: return 2;
        case TINYGLTF_TYPE_VEC3: return 3;
        case TINYGLTF_TYPE_VEC4: return 4;
        case TINYGLTF_TYPE_MAT4: return 16;
        default: return 0;
        }
    }
    View view(int index, const std::string &use, std::initializer_list<int> types,
              const std::vector<int> &components) const {
        if (index < 0 || size_t(index) >= g_.accessors.size())
            fail(use + ": accessor " + std::to_string(index) + " does not exist (" + str(g_.accessors.size()) +
                 " accessors)");
        const auto &a = g_.accessors[size_t(index)];
        const std::string at = use + ": accessor " + std::to_string(index);
        if (a.bufferView >= 0 && size_t(a.bufferView) >= g_.bufferViews.size())
            fail(at + ": bufferView " + std::to_string(a.bufferView) + " does not exist (" +
                 str(g_.bufferViews.size()) + " buffer views)");
        if (std::find(types.begin(), types.end(), a.type) == types.end())
            fail(at + ": type " + std::to_string(a.type) + " is not allowed here");
        if (std::find(components.begin(), components.end(), a.componentType) == components.end())
            fail(at + ": componentType " + std::to_string(a.componentType) + " is not allowed here");
        if (a.count == 0) fail(at + ": count is 0");
        if (a.bufferView < 0) { // no data: every element is zero (glTF 2.0, 3.6.2.4)
            static const unsigned char zeros[64] = {};
            View v;
            v.base = zeros, v.stride = 0, v.count = a.count, v.component = a.componentType,
            v.components = type_components(a.type);
            v.normalized = a.normalized;
            return a.sparse.isSparse ? sparse(index, at, v) : v;
        }
        const auto &bv = g_.bufferViews[size_t(a.bufferView)];
        const size_t elem = size_t(component_bytes(a.componentType)) * size_t(type_components(a.type));
        const size_t stride = bv.byteStride ? bv.byteStride : elem;
        if (stride < elem)
            fail(at + ": bufferView " + std::to_string(a.bufferView) + "'s byteStride " + str(stride) +
                 " is smaller than an element (" + str(elem) + " bytes)");
        if (a.byteOffset % size_t(component_bytes(a.componentType)) != 0)
            fail(at + ": byteOffset " + str(a.byteOffset) + " is not aligned to its component size");
        // Overflow-free: count is bounded by the view's length before multiplying.
        if (a.byteOffset > bv.byteLength || (a.count - 1) > (bv.byteLength - a.byteOffset) / stride ||
            (a.count - 1) * stride + elem > bv.byteLength - a.byteOffset)
            fail(at + ": " + str(a.count) + " elements of " + str(elem) + " bytes (stride " + str(stride) +
                 ") from byte " + str(a.byteOffset) + " run past bufferView " + std::to_string(a.bufferView) + " of " +
                 str(bv.byteLength) + " bytes");
        View v;
        v.base = g_.buffers[size_t(bv.buffer)].data.data() + bv.byteOffset + a.byteOffset;
        v.stride = stride, v.count = a.count, v.component = a.componentType, v.components = type_components(a.type);
        v.normalized = a.normalized;
        return a.sparse.isSparse ? sparse(index, at, v) : v;
    }
    // A sparse accessor (glTF 2.0, 3.6.2.3): its dense elements (`dense`, zeros without a
    // bufferView) copied, then the elements its indices name replaced by its values. The copy is
    // kept for the load, bounded by max_file_bytes before it is made.
    View sparse(int index, const std::string &at, View dense) const {
        const auto &a = g_.accessors[size_t(index)];
        const auto &sp = a.sparse;
        const std::string where = at + " sparse";
        const size_t elem = size_t(component_bytes(a.componentType)) * size_t(dense.components);
        if (sp.count < 1 || size_t(sp.count) > a.count)
            fail(where + ": count " + std::to_string(sp.count) + " is not in 1.." + str(a.count) +
                 " (the accessor's count)");
        if (a.count > limits_.max_file_bytes / elem)
            fail(where + ": " + str(a.count) + " elements of " + str(elem) + " bytes are over max_file_bytes (" +
                 str(limits_.max_file_bytes) + ")");
        const auto cached = sparse_.find(index);
        if (cached == sparse_.end()) {
            const size_t n = size_t(sp.count);
            const int ic = sp.indices.componentType;
            if (ic != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ic != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                ic != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
                fail(where + ": indices componentType " + std::to_string(ic) +
                     " is not UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
            // Indices and values are tightly packed runs inside their buffer views.
            auto region = [&](int bv_index, int offset, size_t item, const char *what) {
                const std::string w = where + " " + what;
                if (bv_index < 0 || size_t(bv_index) >= g_.bufferViews.size())
                    fail(w + ": bufferView " + std::to_string(bv_index) + " does not exist (" +
                         str(g_.bufferViews.size()) + " buffer views)");
                const auto &bv = g_.bufferViews[size_t(bv_index)];
                if (bv.byteStride != 0)
                    fail(w + ": bufferView " + std::to_string(bv_index) +
                         " has a byteStride; sparse indices and values are tightly packed");
                const size_t align = std::string(what) == "indices" ? item : size_t(component_bytes(a.componentType));
                if (offset < 0 || size_t(offset) % align != 0)
                    fail(w + ": byteOffset " + std::to_string(offset) + " is negative or not aligned to " + str(align) +
                         " bytes");
                if (size_t(offset) > bv.byteLength || n > (bv.byteLength - size_t(offset)) / item)
                    fail(w + ": " + str(n) + " elements of " + str(item) + " bytes from byte " +
                         std::to_string(offset) + " run past bufferView " + std::to_string(bv_index) + " of " +
                         str(bv.byteLength) + " bytes");
                return g_.buffers[size_t(bv.buffer)].data.data() + bv.byteOffset + size_t(offset);
            };
            View indices;
            indices.base = region(sp.indices.bufferView, sp.indices.byteOffset, size_t(component_bytes(ic)), "indices");
            indices.stride = size_t(component_bytes(ic)), indices.count = n, indices.component = ic,
            indices.components = 1;
            const unsigned char *values = region(sp.values.bufferView, sp.values.byteOffset, elem, "values");
            std::vector<unsigned char> data(a.count * elem);
            for (size_t i = 0; i < a.count; ++i)
                std::memcpy(data.data() + i * elem, dense.base + i * dense.stride, elem);
            uint32_t previous = 0;
            for (size_t k = 0; k < n; ++k) {
                const uint32_t i = integer(indices, k, 0);
                if (i >= a.count)
                    fail(where + " indices: element " + str(k) + " is " + str(i) + ", past the accessor's " +
                         str(a.count) + " elements");
                if (k > 0 && i <= previous)
                    fail(where + " indices: element " + str(k) + " is " + str(i) + " after " + str(previous) +
                         "; sparse indices must be strictly increasing");
                previous = i;
                std::memcpy(data.data() + size_t(i) * elem, values + k * elem, elem);
            }
            sparse_.emplace(index, std::move(data));
        }
        View v = dense;
        v.base = sparse_.at(index).data(), v.stride = elem;
        return v;
    }
    static float component(const View &v, size_t i, int c) {
        const unsigned char *p = v.base + i * v.stride + size_t(c) * size_t(component_bytes(v.component));
        switch (v.component) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            float f;
            std::memcpy(&f, p, 4);
            return f;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return v.normalized ? float(*p) / 255.0f : float(*p);
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            int8_t s;
            std::memcpy(&s, p, 1);
            return v.normalized ? std::max(float(s) / 127.0f, -1.0f) : float(s);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t s;
            std::memcpy(&s, p, 2);
            return v.normalized ? float(s) / 65535.0f : float(s);
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            int16_t s;
            std::memcpy(&s, p, 2);
            return v.normalized ? std::max(float(s) / 32767.0f, -1.0f) : float(s);
        }
        default: return 0.0f;
        }
    }
    static uint32_t integer(const View &v, size_t i, int c) {
        const unsigned char *p = v.base + i * v.stride + size_t(c) * size_t(component_bytes(v.component));
        switch (v.component) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return *p;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t s;
            std::memcpy(&s, p, 2);
            return s;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            uint32_t s;
            std::memcpy(&s, p, 4);
            return s;
        }
        default: return 0;
        }
    }

    // A vertex attribute's accessor: float as glTF 2.0 has them (TEXCOORD also normalized
    // UNSIGNED_BYTE/SHORT), or with KHR_mesh_quantization the integer types it allows: POSITION
    // and TEXCOORD any 8/16-bit type, normalized or not; NORMAL normalized BYTE or SHORT; morph
    // target deltas BYTE or SHORT.
    enum Semantic { k_position, k_normal, k_tangent, k_texcoord, k_target };
    View attribute(int index, const std::string &use, int type, Semantic semantic) const {
        using I = std::vector<int>;
        constexpr int f = TINYGLTF_COMPONENT_TYPE_FLOAT, b = TINYGLTF_COMPONENT_TYPE_BYTE,
                      ub = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, s = TINYGLTF_COMPONENT_TYPE_SHORT,
                      us = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
        const I quantized =
            semantic == k_normal || semantic == k_tangent || semantic == k_target ? I{f, b, s} : I{f, b, ub, s, us};
        const I core = semantic == k_texcoord ? I{f, ub, us} : I{f};
        if (index >= 0 && size_t(index) < g_.accessors.size()) {
            const auto &a = g_.accessors[size_t(index)];
            const I &allowed = quantized_ ? quantized : core;
            if (std::find(allowed.begin(), allowed.end(), a.componentType) == allowed.end() && !quantized_ &&
                std::find(quantized.begin(), quantized.end(), a.componentType) != quantized.end())
                fail(use + ": accessor " + std::to_string(index) + " has integer componentType " +
                     std::to_string(a.componentType) +
                     ", which needs the extension KHR_mesh_quantization in extensionsRequired");
            const bool must_normalize = a.componentType != f && (semantic == k_normal || semantic == k_tangent ||
                                                                 (!quantized_ && semantic == k_texcoord));
            if (must_normalize && !a.normalized)
                fail(use + ": accessor " + std::to_string(index) +
                     " has integer components that are not normalized (required here)");
        }
        return view(index, use, {type}, quantized_ ? quantized : core);
    }

    static std::string prim_at(size_t mesh, size_t prim) { return "mesh " + str(mesh) + " primitive " + str(prim); }

    // The vertex limit is checked from the accessors' counts before any vertex is decoded.
    void count_vertices() const {
        uint64_t total = 0;
        for (size_t m = 0; m < g_.meshes.size(); ++m)
            for (size_t p = 0; p < g_.meshes[m].primitives.size(); ++p) {
                const auto &prim = g_.meshes[m].primitives[p];
                const auto it = prim.attributes.find("POSITION");
                if (it == prim.attributes.end() || it->second < 0 || size_t(it->second) >= g_.accessors.size())
                    continue;
                uint64_t n = g_.accessors[size_t(it->second)].count;
                if (prim.indices >= 0 && size_t(prim.indices) < g_.accessors.size() &&
                    prim.attributes.find("NORMAL") == prim.attributes.end())
                    n = std::max<uint64_t>(n, g_.accessors[size_t(prim.indices)].count); // flat normals un-index
                total += n * (1 + prim.targets.size()); // each morph target holds a delta per vertex
                if (total > limits_.max_vertices)
                    fail(prim_at(m, p) + ": the model has more than " + str(limits_.max_vertices) +
                         " vertices (max_vertices); raise the limit or simplify the model");
            }
    }

    void samplers() {
        auto one_of = [&](int v, std::initializer_list<int> allowed, const std::string &what) {
            if (std::find(allowed.begin(), allowed.end(), v) == allowed.end())
                fail(what + " " + std::to_string(v) + " is not a glTF value for it");
        };
        for (size_t k = 0; k < g_.samplers.size(); ++k) {
            const auto &src = g_.samplers[k];
            const std::string at = "sampler " + str(k);
            Sampler d;
            if (src.magFilter != -1)
                one_of(src.magFilter, {9728, 9729}, at + ": magFilter"), d.mag_filter = src.magFilter;
            if (src.minFilter != -1)
                one_of(src.minFilter, {9728, 9729, 9984, 9985, 9986, 9987}, at + ": minFilter"),
                    d.min_filter = src.minFilter;
            one_of(src.wrapS, {33071, 33648, 10497}, at + ": wrapS");
            one_of(src.wrapT, {33071, 33648, 10497}, at + ": wrapT");
            d.wrap_s = src.wrapS, d.wrap_t = src.wrapT;
            m_.samplers.push_back(d);
        }
    }

    // KHR_texture_transform on a textureInfo: the spec's matrix, translation * rotation * scale,
    // and its texCoord override.
    void texture_transform(const tinygltf::ExtensionMap &extensions, const std::string &at, TextureRef &d) {
        const auto it = extensions.find("KHR_texture_transform");
        if (it == extensions.end()) return;
        const tinygltf::Value &t = it->second;
        const std::string where = at + ": KHR_texture_transform";
        if (!t.IsObject()) fail(where + " is not an object");
        auto number = [&](const tinygltf::Value &v, const std::string &what) {
            if (!v.IsNumber()) fail(where + ": " + what + " is not a number");
            const double x = v.GetNumberAsDouble();
            if (!std::isfinite(x)) fail(where + ": " + what + " is not finite");
            return float(x);
        };
        auto pair = [&](const char *key, glm::vec2 value) {
            if (!t.Has(key)) return value;
            const tinygltf::Value &v = t.Get(key);
            if (!v.IsArray() || v.ArrayLen() != 2) fail(where + ": " + key + " is not an array of 2 numbers");
            return glm::vec2(number(v.Get(0), key), number(v.Get(1), key));
        };
        const glm::vec2 offset = pair("offset", glm::vec2(0.0f)), scale = pair("scale", glm::vec2(1.0f));
        const float r = t.Has("rotation") ? number(t.Get("rotation"), "rotation") : 0.0f;
        const glm::mat3 translation(1, 0, 0, 0, 1, 0, offset.x, offset.y, 1);
        const glm::mat3 rotation(std::cos(r), std::sin(r), 0, -std::sin(r), std::cos(r), 0, 0, 0, 1);
        const glm::mat3 scaling(scale.x, 0, 0, 0, scale.y, 0, 0, 0, 1);
        d.uv_transform = translation * rotation * scaling;
        if (t.Has("texCoord")) {
            const tinygltf::Value &c = t.Get("texCoord");
            if (!c.IsInt() || c.GetNumberAsInt() < 0) fail(where + ": texCoord is not a non-negative integer");
            d.tex_coord = c.GetNumberAsInt();
        }
    }

    void materials() {
        samplers();
        m_.textures.resize(g_.images.size());
        std::vector<bool> image_ready(g_.images.size(), false);
        for (size_t k = 0; k < g_.materials.size(); ++k) {
            const auto &src = g_.materials[k];
            const std::string at = "material " + str(k);
            // A textureInfo: its texture, sampler, image (decoded once, on first use), texCoord
            // and KHR_texture_transform; `srgb` for colour, else data.
            auto texture = [&](int t, int tex_coord, const tinygltf::ExtensionMap &extensions, const char *what,
                               bool srgb) {
                TextureRef r;
                if (t < 0) return r;
                if (size_t(t) >= g_.textures.size())
                    fail(at + ": " + what + " " + std::to_string(t) + " does not exist");
                r.tex_coord = tex_coord;
                texture_transform(extensions, at + " " + what, r);
                if (r.tex_coord < 0 || r.tex_coord > 1) {
                    warn(at + ": " + what + " uses TEXCOORD_" + std::to_string(r.tex_coord) +
                         " (only 0 and 1 are loaded); the texture is ignored");
                    return TextureRef{};
                }
                const int sampler = g_.textures[size_t(t)].sampler;
                if (sampler >= int(g_.samplers.size()))
                    fail("texture " + std::to_string(t) + ": sampler " + std::to_string(sampler) + " does not exist");
                r.sampler = sampler < 0 ? -1 : sampler;
                const int img = g_.textures[size_t(t)].source;
                if (img < 0 || size_t(img) >= g_.images.size())
                    fail("texture " + std::to_string(t) + ": image " + std::to_string(img) + " does not exist");
                if (!image_ready[size_t(img)]) {
                    m_.textures[size_t(img)] = image(size_t(img));
                    image_ready[size_t(img)] = true;
                }
                (srgb ? m_.textures[size_t(img)].srgb : m_.textures[size_t(img)].linear) = true;
                r.texture = img;
                return r;
            };
            auto number = [&](double v, const std::string &what, double lo, double hi) {
                if (!std::isfinite(v) || v < lo || v > hi)
                    fail(at + ": " + what + " is " + std::to_string(v) + ", not a number in " + std::to_string(lo) +
                         ".." + (std::isinf(hi) ? std::string("inf") : std::to_string(hi)));
                return float(v);
            };
            Material d;
            const auto &pbr = src.pbrMetallicRoughness;
            const auto &f = pbr.baseColorFactor;
            if (f.size() != 4) fail(at + ": baseColorFactor has " + str(f.size()) + " numbers, not 4");
            for (int c = 0; c < 4; ++c) {
                d.base_color[c] = float(f[size_t(c)]);
                if (!std::isfinite(d.base_color[c])) fail(at + ": baseColorFactor is not finite");
            }
            if (src.alphaMode != "OPAQUE" && src.alphaMode != "MASK" && src.alphaMode != "BLEND")
                fail(at + ": alphaMode '" + src.alphaMode + "' is not OPAQUE, MASK or BLEND");
            d.mask = src.alphaMode == "MASK";
            d.blend = src.alphaMode == "BLEND";
            d.double_sided = src.doubleSided;
            d.cutoff = float(src.alphaCutoff);
            if (!std::isfinite(d.cutoff)) fail(at + ": alphaCutoff is not finite");
            static_cast<TextureRef &>(d) = texture(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                                                   pbr.baseColorTexture.extensions, "baseColorTexture", true);
            d.metallic = number(pbr.metallicFactor, "metallicFactor", 0, 1);
            d.roughness = number(pbr.roughnessFactor, "roughnessFactor", 0, 1);
            d.metallic_roughness = texture(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
                                           pbr.metallicRoughnessTexture.extensions, "metallicRoughnessTexture", false);
            d.normal = texture(src.normalTexture.index, src.normalTexture.texCoord, src.normalTexture.extensions,
                               "normalTexture", false);
            d.normal_scale = number(src.normalTexture.scale, "normalTexture.scale", -1e6, 1e6);
            d.occlusion = texture(src.occlusionTexture.index, src.occlusionTexture.texCoord,
                                  src.occlusionTexture.extensions, "occlusionTexture", false);
            d.occlusion_strength = number(src.occlusionTexture.strength, "occlusionTexture.strength", 0, 1);
            d.emissive_map = texture(src.emissiveTexture.index, src.emissiveTexture.texCoord,
                                     src.emissiveTexture.extensions, "emissiveTexture", true);
            const auto &e = src.emissiveFactor;
            if (e.size() != 3) fail(at + ": emissiveFactor has " + str(e.size()) + " numbers, not 3");
            for (int c = 0; c < 3; ++c) d.emissive[c] = number(e[size_t(c)], "emissiveFactor", 0, 1);
            const auto strength = src.extensions.find("KHR_materials_emissive_strength");
            if (strength != src.extensions.end()) {
                const tinygltf::Value &v = strength->second;
                const std::string where = at + ": KHR_materials_emissive_strength";
                if (!v.IsObject()) fail(where + " is not an object");
                if (v.Has("emissiveStrength")) {
                    if (!v.Get("emissiveStrength").IsNumber()) fail(where + ": emissiveStrength is not a number");
                    d.emissive *= number(v.Get("emissiveStrength").GetNumberAsDouble(),
                                         "KHR_materials_emissive_strength emissiveStrength", 0, INFINITY);
                }
            }
            m_.materials.push_back(d);
        }
    }

    // Every image, embedded or external, is decoded by decode_image from its encoded bytes.
    Texture image(size_t k) {
        const auto &im = g_.images[k];
        const std::string at = "image " + str(k);
        std::vector<unsigned char> external;
        const std::vector<unsigned char> *bytes = nullptr;
        if (!im.uri.empty() && im.uri.rfind("data:", 0) != 0) {
            if (!read_file || !*read_file) fail(at + ": external image '" + im.uri + "' cannot be read here");
            try {
                external = (*read_file)(strip_dot(im.uri), limits_.max_file_bytes);
            } catch (const std::exception &e) {
                fail(at + ": " + e.what());
            }
            bytes = &external;
        } else {
            if (k >= embedded.size() || embedded[k].empty())
                fail(at + ": the embedded image has no data (no bufferView and no data URI)");
            bytes = &embedded[k];
        }
        if (!decode_image || !*decode_image) fail(at + ": images cannot be decoded here");
        Texture t;
        try {
            t = (*decode_image)(name_ + ": " + at + (external.empty() ? "" : " ('" + im.uri + "')"), *bytes,
                                limits_.max_texture_pixels);
        } catch (const std::exception &e) {
            std::string why = e.what();
            if (why.find("too_large") != std::string::npos)
                why += " (max_texture_pixels is " + str(limits_.max_texture_pixels) + ")";
            fail(why.rfind(name_ + ": ", 0) == 0 ? why.substr(name_.size() + 2) : at + ": " + why);
        }
        if (t.width == 0 || t.height == 0 || t.rgba.size() != size_t(t.width) * t.height * 4)
            fail(at + ": decoded to no pixels");
        if (uint64_t(t.width) * t.height > limits_.max_texture_pixels)
            fail(at + ": " + str(t.width) + "x" + str(t.height) + " pixels is over the limit of " +
                 str(limits_.max_texture_pixels) + " (max_texture_pixels); use a smaller texture");
        if (bytes != &external) std::vector<unsigned char>().swap(embedded[k]); // decoded once, by image_ready
        return t;
    }

    void meshes() {
        mesh_primitives_.resize(g_.meshes.size());
        mesh_targets_.assign(g_.meshes.size(), 0);
        for (size_t m = 0; m < g_.meshes.size(); ++m) {
            const auto &prims = g_.meshes[m].primitives;
            for (size_t p = 0; p < prims.size(); ++p) {
                if (prims[p].targets.size() != prims[0].targets.size())
                    fail(prim_at(m, p) + ": has " + str(prims[p].targets.size()) +
                         " morph targets but primitive 0 has " + str(prims[0].targets.size()) +
                         " (every primitive of a mesh has the same number)");
                primitive(m, p);
            }
            if (!prims.empty()) mesh_targets_[m] = prims[0].targets.size();
            const auto &w = g_.meshes[m].weights;
            if (!w.empty() && w.size() != mesh_targets_[m])
                fail("mesh " + str(m) + ": weights has " + str(w.size()) + " numbers for " + str(mesh_targets_[m]) +
                     " morph targets");
            for (double x : w)
                if (!std::isfinite(x)) fail("mesh " + str(m) + ": weights has a non-finite number");
        }
        // Rest weights per node: its own, else its mesh's, else zero.
        for (size_t k = 0; k < m_.nodes.size(); ++k) {
            Node &n = m_.nodes[k];
            const size_t targets = n.mesh >= 0 ? mesh_targets_[size_t(n.mesh)] : 0;
            if (!n.weights.empty() && n.weights.size() != targets)
                fail("node " + str(k) + ": weights has " + str(n.weights.size()) + " numbers for the " + str(targets) +
                     " morph targets of its mesh");
            if (n.weights.empty() && targets) {
                const auto &w = g_.meshes[size_t(n.mesh)].weights;
                n.weights.assign(targets, 0.0f);
                for (size_t t = 0; t < w.size(); ++t) n.weights[t] = float(w[t]);
            }
        }
    }

    void primitive(size_t m, size_t p) {
        const auto &src = g_.meshes[m].primitives[p];
        const std::string at = prim_at(m, p);
        if (src.mode < 4 && src.mode >= 0) {
            warn(at + ": mode " + std::to_string(src.mode) + " (points or lines) is not drawn");
            return;
        }
        if (src.mode > 6 || src.mode < 0)
            fail(at + ": mode " + std::to_string(src.mode) + " is not a glTF primitive mode (0..6)");
        if (src.material >= 0 && size_t(src.material) >= g_.materials.size())
            fail(at + ": material " + std::to_string(src.material) + " does not exist");
        auto attr = [&](const char *n) {
            const auto it = src.attributes.find(n);
            return it == src.attributes.end() ? -1 : it->second;
        };
        if (attr("POSITION") < 0) fail(at + ": has no POSITION attribute");
        const View pos = attribute(attr("POSITION"), at + " POSITION", TINYGLTF_TYPE_VEC3, k_position);
        const size_t n = pos.count;
        auto same_count = [&](const View &v, const char *what, int index) {
            if (v.count != n)
                fail(at + " " + what + ": accessor " + std::to_string(index) + " has " + str(v.count) +
                     " elements but POSITION has " + str(n));
        };
        View nor, tan, uv, uv1, color, joints, weights;
        const bool has_normal = attr("NORMAL") >= 0, has_uv = attr("TEXCOORD_0") >= 0,
                   has_uv1 = attr("TEXCOORD_1") >= 0;
        // Without NORMAL the normals are flat and glTF says supplied tangents are ignored.
        const bool has_tangent = has_normal && attr("TANGENT") >= 0;
        const bool has_color = attr("COLOR_0") >= 0;
        const bool skinned = attr("JOINTS_0") >= 0 && attr("WEIGHTS_0") >= 0;
        if (has_normal)
            nor = attribute(attr("NORMAL"), at + " NORMAL", TINYGLTF_TYPE_VEC3, k_normal),
            same_count(nor, "NORMAL", attr("NORMAL"));
        if (has_tangent)
            tan = attribute(attr("TANGENT"), at + " TANGENT", TINYGLTF_TYPE_VEC4, k_tangent),
            same_count(tan, "TANGENT", attr("TANGENT"));
        if (has_uv)
            uv = attribute(attr("TEXCOORD_0"), at + " TEXCOORD_0", TINYGLTF_TYPE_VEC2, k_texcoord),
            same_count(uv, "TEXCOORD_0", attr("TEXCOORD_0"));
        if (has_uv1)
            uv1 = attribute(attr("TEXCOORD_1"), at + " TEXCOORD_1", TINYGLTF_TYPE_VEC2, k_texcoord),
            same_count(uv1, "TEXCOORD_1", attr("TEXCOORD_1"));
        if (has_color) {
            color = view(attr("COLOR_0"), at + " COLOR_0", {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4},
                         {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                          TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
            same_count(color, "COLOR_0", attr("COLOR_0"));
            if (color.component != TINYGLTF_COMPONENT_TYPE_FLOAT && !color.normalized)
                fail(at + " COLOR_0: accessor " + std::to_string(attr("COLOR_0")) +
                     " has integer components that are not normalized (glTF requires \"normalized\": true)");
        }
        if (skinned) {
            joints = view(attr("JOINTS_0"), at + " JOINTS_0", {TINYGLTF_TYPE_VEC4},
                          {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
            weights = view(attr("WEIGHTS_0"), at + " WEIGHTS_0", {TINYGLTF_TYPE_VEC4},
                           {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                            TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
            same_count(joints, "JOINTS_0", attr("JOINTS_0"));
            same_count(weights, "WEIGHTS_0", attr("WEIGHTS_0"));
        }
        // Morph targets: VEC3 deltas (float, or integers under KHR_mesh_quantization), as many as
        // the vertices.
        std::vector<View> target_pos(src.targets.size()), target_nor(src.targets.size()),
            target_tan(src.targets.size());
        for (size_t t = 0; t < src.targets.size(); ++t)
            for (const auto &[semantic, index] : src.targets[t]) {
                const std::string what = "target " + str(t) + " " + semantic;
                if (semantic != "POSITION" && semantic != "NORMAL" && semantic != "TANGENT") {
                    warn(at + " " + what + ": only POSITION, NORMAL and TANGENT are morphed; ignored");
                    continue;
                }
                const View v =
                    attribute(index, at + " " + what, TINYGLTF_TYPE_VEC3, semantic == "POSITION" ? k_target : k_normal);
                same_count(v, what.c_str(), index);
                if (semantic == "POSITION") target_pos[t] = v;
                else if (semantic == "NORMAL") target_nor[t] = v;
                else target_tan[t] = v;
            }
        // The triangle list, every index checked against the vertex count.
        std::vector<uint32_t> list;
        if (src.indices >= 0) {
            const View iv = view(src.indices, at + " indices", {TINYGLTF_TYPE_SCALAR},
                                 {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                  TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT});
            list.resize(iv.count);
            for (size_t i = 0; i < iv.count; ++i) {
                list[i] = integer(iv, i, 0);
                if (list[i] >= n)
                    fail(at + " indices: accessor " + std::to_string(src.indices) + " element " + str(i) + " is " +
                         str(list[i]) + ", past the " + str(n) + " vertices; the index data is corrupt");
            }
        } else {
            list.resize(n);
            for (size_t i = 0; i < n; ++i) list[i] = uint32_t(i);
        }
        if (src.mode == TINYGLTF_MODE_TRIANGLES && list.size() % 3 != 0)
            fail(at + ": " + str(list.size()) + (src.indices >= 0 ? " indices" : " vertices") +
                 " is not a multiple of 3 for TRIANGLES");
        if ((src.mode == TINYGLTF_MODE_TRIANGLE_STRIP || src.mode == TINYGLTF_MODE_TRIANGLE_FAN) && list.size() < 3) {
            warn(at + ": a triangle " + std::string(src.mode == TINYGLTF_MODE_TRIANGLE_FAN ? "fan" : "strip") + " of " +
                 str(list.size()) + " indices draws nothing; dropped");
            return;
        }
        std::vector<uint32_t> tris;
        if (src.mode == TINYGLTF_MODE_TRIANGLES) tris = std::move(list);
        else
            for (size_t i = 2; i < list.size(); ++i) {
                if (src.mode == TINYGLTF_MODE_TRIANGLE_FAN) tris.insert(tris.end(), {list[0], list[i - 1], list[i]});
                else if (i % 2 == 0) tris.insert(tris.end(), {list[i - 2], list[i - 1], list[i]});
                else tris.insert(tris.end(), {list[i - 1], list[i - 2], list[i]});
            }
        // Vertices with a non-finite position are skipped with the triangles that use them.
        std::vector<bool> bad(n, false);
        size_t bad_count = 0;
        for (size_t i = 0; i < n; ++i)
            for (int c = 0; c < 3; ++c)
                if (!std::isfinite(component(pos, i, c))) bad[i] = true;
        for (size_t i = 0; i < n; ++i) bad_count += bad[i];
        if (bad_count) {
            std::vector<uint32_t> kept;
            for (size_t t = 0; t + 2 < tris.size(); t += 3)
                if (!bad[tris[t]] && !bad[tris[t + 1]] && !bad[tris[t + 2]])
                    kept.insert(kept.end(), {tris[t], tris[t + 1], tris[t + 2]});
            warn(at + " POSITION: accessor " + std::to_string(attr("POSITION")) + " has " + str(bad_count) +
                 " non-finite vertices; " + str((tris.size() - kept.size()) / 3) + " triangles using them are skipped");
            tris = std::move(kept);
        }
        if (tris.empty()) {
            warn(at + ": no triangle is left to draw; dropped");
            return;
        }
        Primitive out;
        out.material = src.material;
        out.skinned = skinned;
        out.first_vertex = uint32_t(m_.vertices.size());
        out.first_index = uint32_t(m_.indices.size());
        auto vertex = [&](size_t i) {
            Vertex v{};
            for (int c = 0; c < 3; ++c) v.position[c] = component(pos, i, c);
            if (has_normal)
                for (int c = 0; c < 3; ++c) {
                    v.normal[c] = component(nor, i, c);
                    if (!std::isfinite(v.normal[c]))
                        v.normal[0] = v.normal[1] = v.normal[2] = 0.0f, c = 3, ++bad_normals_;
                }
            if (has_tangent) {
                for (int c = 0; c < 4; ++c) v.tangent[c] = component(tan, i, c);
                v.tangent[3] = v.tangent[3] < 0.0f ? -1.0f : 1.0f; // glTF writes +-1; keep only the sign
                for (int c = 0; c < 3; ++c)
                    if (!std::isfinite(v.tangent[c]))
                        v.tangent[0] = v.tangent[1] = v.tangent[2] = v.tangent[3] = 0.0f, c = 3, ++bad_tangents_;
            }
            if (has_uv)
                for (int c = 0; c < 2; ++c) {
                    v.uv[c] = component(uv, i, c);
                    if (!std::isfinite(v.uv[c])) v.uv[c] = 0.0f, ++bad_uvs_;
                }
            if (has_uv1)
                for (int c = 0; c < 2; ++c) {
                    v.uv1[c] = component(uv1, i, c);
                    if (!std::isfinite(v.uv1[c])) v.uv1[c] = 0.0f, ++bad_uvs_;
                }
            for (int c = 0; c < 4; ++c) {
                v.color[c] = has_color && c < color.components ? component(color, i, c) : 1.0f;
                if (!std::isfinite(v.color[c])) v.color[c] = 1.0f, ++bad_colors_;
            }
            return v;
        };
        auto skin_of = [&](size_t i) {
            Skinning s{};
            float sum = 0.0f;
            for (int c = 0; c < 4; ++c) {
                s.joints[c] = uint16_t(integer(joints, i, c));
                s.weights[c] = component(weights, i, c);
                if (!std::isfinite(s.weights[c]) || s.weights[c] < 0) s.weights[c] = 0.0f, ++bad_weights_;
                sum += s.weights[c];
            }
            if (sum > 0)
                for (float &w : s.weights) w /= sum;
            return s;
        };
        const size_t before_tangents = bad_tangents_;
        const size_t before_normals = bad_normals_, before_uvs = bad_uvs_, before_weights = bad_weights_,
                     before_colors = bad_colors_;
        std::vector<uint32_t> source; // the glTF vertex each drawn vertex is, for morph targets
        if (has_normal) {
            for (size_t i = 0; i < n; ++i) {
                m_.vertices.push_back(vertex(i));
                if (skinned) skin_buffer_.push_back(skin_of(i));
                source.push_back(uint32_t(i));
            }
            for (uint32_t t : tris) m_.indices.push_back(out.first_vertex + t);
        } else {
            // Flat normals: each triangle gets its own three vertices with the face's normal.
            for (size_t t = 0; t + 2 < tris.size(); t += 3) {
                Vertex v[3] = {vertex(tris[t]), vertex(tris[t + 1]), vertex(tris[t + 2])};
                const glm::vec3 a = glm::make_vec3(v[0].position), b = glm::make_vec3(v[1].position),
                                c = glm::make_vec3(v[2].position);
                glm::vec3 nrm = glm::cross(b - a, c - a);
                const float len = glm::length(nrm);
                nrm = len > 0 && std::isfinite(len) ? nrm / len : glm::vec3(0.0f);
                for (int k = 0; k < 3; ++k) {
                    std::memcpy(v[k].normal, glm::value_ptr(nrm), sizeof v[k].normal);
                    m_.indices.push_back(uint32_t(m_.vertices.size()));
                    m_.vertices.push_back(v[k]);
                    if (skinned) skin_buffer_.push_back(skin_of(tris[t + size_t(k)]));
                    source.push_back(tris[t + size_t(k)]);
                }
            }
        }
        if (bad_normals_ > before_normals)
            warn(at + " NORMAL: " + str(bad_normals_ - before_normals) + " non-finite normals are set to zero");
        if (bad_tangents_ > before_tangents)
            warn(at + " TANGENT: " + str(bad_tangents_ - before_tangents) + " non-finite tangents are set to zero");
        if (bad_uvs_ > before_uvs)
            warn(at + " TEXCOORD_0/1: " + str(bad_uvs_ - before_uvs) + " non-finite coordinates are set to zero");
        if (bad_colors_ > before_colors)
            warn(at + " COLOR_0: " + str(bad_colors_ - before_colors) + " non-finite components are set to 1");
        if (bad_weights_ > before_weights)
            warn(at + " WEIGHTS_0: " + str(bad_weights_ - before_weights) +
                 " negative or non-finite weights are set to zero");
        if (m_.vertices.size() > limits_.max_vertices)
            fail(at + ": the model has more than " + str(limits_.max_vertices) + " vertices (max_vertices)");
        out.vertex_count = uint32_t(m_.vertices.size()) - out.first_vertex;
        out.index_count = uint32_t(m_.indices.size()) - out.first_index;
        // A normal map without supplied tangents: generated from the map's UVs.
        const int normal_map_uvs = src.material >= 0 && m_.materials[size_t(src.material)].normal.texture >= 0
                                       ? m_.materials[size_t(src.material)].normal.tex_coord
                                       : -1;
        if (!has_tangent && normal_map_uvs >= 0)
            generate_tangents(m_.vertices, out.first_vertex, out.vertex_count, m_.indices.data() + out.first_index,
                              out.index_count, normal_map_uvs);
        out.lo = glm::vec3(INFINITY), out.hi = glm::vec3(-INFINITY);
        for (uint32_t i = out.first_vertex; i < out.first_vertex + out.vertex_count; ++i) {
            out.lo = glm::min(out.lo, glm::make_vec3(m_.vertices[i].position));
            out.hi = glm::max(out.hi, glm::make_vec3(m_.vertices[i].position));
        }
        if (!src.targets.empty()) {
            Morph mo;
            mo.first_vertex = out.first_vertex, mo.count = out.vertex_count, mo.targets = uint32_t(src.targets.size());
            mo.position.assign(size_t(mo.targets) * mo.count, glm::vec3(0.0f));
            if (has_normal) mo.normal.assign(mo.position.size(), glm::vec3(0.0f));
            if (has_tangent) mo.tangent.assign(mo.position.size(), glm::vec3(0.0f));
            size_t bad = 0;
            auto delta = [&](const View &v, uint32_t i) {
                glm::vec3 d(0.0f);
                if (!v.base) return d;
                for (int c = 0; c < 3; ++c) d[c] = component(v, i, c);
                if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.z)) d = glm::vec3(0.0f), ++bad;
                return d;
            };
            for (uint32_t t = 0; t < mo.targets; ++t)
                for (uint32_t j = 0; j < mo.count; ++j) {
                    mo.position[size_t(t) * mo.count + j] = delta(target_pos[t], source[j]);
                    if (has_normal) mo.normal[size_t(t) * mo.count + j] = delta(target_nor[t], source[j]);
                    if (has_tangent) mo.tangent[size_t(t) * mo.count + j] = delta(target_tan[t], source[j]);
                }
            if (bad) warn(at + ": " + str(bad) + " non-finite morph target deltas are set to zero");
            out.morph = int(m_.morphs.size());
            m_.morphs.push_back(std::move(mo));
        }
        skinned_ranges_.push_back({out.first_vertex, out.vertex_count, skinned});
        mesh_primitives_[m].push_back(uint32_t(m_.primitives.size()));
        m_.primitives.push_back(out);
    }

    void skins() {
        // Skinning entries exist only for skinned primitives' vertices; spread them to parallel.
        if (!skin_buffer_.empty()) {
            m_.skinning.assign(m_.vertices.size(), Skinning{});
            size_t from = 0;
            for (const auto &r : skinned_ranges_) {
                if (!r.skinned) continue;
                std::copy(skin_buffer_.begin() + std::ptrdiff_t(from),
                          skin_buffer_.begin() + std::ptrdiff_t(from + r.count), m_.skinning.begin() + r.first);
                from += r.count;
            }
        }
        for (size_t k = 0; k < g_.skins.size(); ++k) {
            const auto &src = g_.skins[k];
            const std::string at = "skin " + str(k);
            if (src.joints.empty()) fail(at + ": has no joints");
            if (src.joints.size() > limits_.max_joints)
                fail(at + ": " + str(src.joints.size()) + " joints is over the limit of " + str(limits_.max_joints) +
                     " (max_joints)");
            Skin d;
            for (int j : src.joints) {
                if (j < 0 || size_t(j) >= g_.nodes.size())
                    fail(at + ": joint node " + std::to_string(j) + " does not exist");
                d.joints.push_back(j);
            }
            d.inverse_bind.assign(d.joints.size(), glm::mat4(1.0f));
            if (src.inverseBindMatrices >= 0) {
                const View v = view(src.inverseBindMatrices, at + " inverseBindMatrices", {TINYGLTF_TYPE_MAT4},
                                    {TINYGLTF_COMPONENT_TYPE_FLOAT});
                if (v.count < d.joints.size())
                    fail(at + ": inverseBindMatrices accessor " + std::to_string(src.inverseBindMatrices) + " has " +
                         str(v.count) + " matrices for " + str(d.joints.size()) + " joints");
                for (size_t j = 0; j < d.joints.size(); ++j)
                    for (int e = 0; e < 16; ++e) {
                        glm::value_ptr(d.inverse_bind[j])[e] = component(v, j, e);
                        if (!std::isfinite(glm::value_ptr(d.inverse_bind[j])[e]))
                            fail(at + ": inverse bind matrix " + str(j) + " is not finite");
                    }
            }
            m_.skins.push_back(std::move(d));
        }
    }

    void animations() {
        for (size_t k = 0; k < g_.animations.size(); ++k) {
            const auto &src = g_.animations[k];
            const std::string at = "animation " + str(k);
            Animation d;
            d.name = src.name;
            for (size_t c = 0; c < src.channels.size(); ++c) {
                const auto &ch = src.channels[c];
                const std::string cat = at + " channel " + str(c);
                if (ch.target_node < 0 || size_t(ch.target_node) >= g_.nodes.size())
                    fail(cat + ": target node " + std::to_string(ch.target_node) + " does not exist");
                if (ch.sampler < 0 || size_t(ch.sampler) >= src.samplers.size())
                    fail(cat + ": sampler " + std::to_string(ch.sampler) + " does not exist");
                const auto &s = src.samplers[size_t(ch.sampler)];
                Channel out;
                out.node = ch.target_node;
                if (ch.target_path == "translation") out.path = Channel::translation;
                else if (ch.target_path == "rotation") out.path = Channel::rotation, out.width = 4;
                else if (ch.target_path == "scale") out.path = Channel::scale;
                else if (ch.target_path == "weights") {
                    out.path = Channel::weights;
                    out.width = uint32_t(m_.nodes[size_t(ch.target_node)].weights.size());
                    if (out.width == 0)
                        fail(cat + ": animates the weights of node " + std::to_string(ch.target_node) +
                             ", whose mesh has no morph targets");
                } else
                    fail(cat + ": target path '" + ch.target_path + "' is not translation, rotation, scale or weights");
                if (s.interpolation == "CUBICSPLINE") out.interpolation = Channel::cubic;
                else if (s.interpolation == "STEP") out.interpolation = Channel::step;
                else if (s.interpolation != "LINEAR" && !s.interpolation.empty())
                    fail(cat + ": interpolation '" + s.interpolation + "' is unknown");
                const View in = view(s.input, cat + " input", {TINYGLTF_TYPE_SCALAR}, {TINYGLTF_COMPONENT_TYPE_FLOAT});
                // Weights are scalars, one per target and key; rotations and weights may be
                // normalized integers (glTF 2.0, 3.11).
                const bool weights = out.path == Channel::weights;
                const View ov =
                    view(s.output, cat + " output",
                         {weights          ? TINYGLTF_TYPE_SCALAR
                          : out.width == 4 ? TINYGLTF_TYPE_VEC4
                                           : TINYGLTF_TYPE_VEC3},
                         out.path == Channel::rotation || weights
                             ? std::vector<int>{TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE,
                                                TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT,
                                                TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT}
                             : std::vector<int>{TINYGLTF_COMPONENT_TYPE_FLOAT});
                if (ov.component != TINYGLTF_COMPONENT_TYPE_FLOAT && !ov.normalized)
                    fail(cat + ": output accessor " + std::to_string(s.output) +
                         " has integer components that are not normalized");
                const size_t per_key = out.interpolation == Channel::cubic ? 3 : 1;
                const size_t scalars = weights ? out.width : 1; // accessor elements per value
                if (ov.count / scalars != in.count * per_key || ov.count % scalars != 0)
                    fail(cat + ": output accessor " + std::to_string(s.output) + " has " + str(ov.count) +
                         " elements for " + str(in.count) + " keys (" + str(per_key * scalars) + " per key)");
                for (size_t i = 0; i < in.count; ++i) {
                    const float t = component(in, i, 0);
                    if (!std::isfinite(t) || t < 0 || (i > 0 && t < out.times.back()))
                        fail(cat + ": input accessor " + std::to_string(s.input) + " key " + str(i) +
                             " time is negative, not finite or decreasing");
                    out.times.push_back(t);
                }
                for (size_t i = 0; i < ov.count * (weights ? 1 : out.width); ++i) {
                    const float v = weights ? component(ov, i, 0) : component(ov, i / out.width, int(i % out.width));
                    if (!std::isfinite(v))
                        fail(cat + ": output accessor " + std::to_string(s.output) + " number " + str(i) +
                             " is not finite");
                    out.values.push_back(v);
                }
                d.duration = std::max(d.duration, out.times.back());
                d.channels.push_back(std::move(out));
            }
            m_.animations.push_back(std::move(d));
        }
    }

    void draws() {
        // Only what the default scene reaches is drawn.
        std::vector<bool> reached(m_.nodes.size(), false);
        std::vector<int> stack = m_.roots;
        while (!stack.empty()) {
            const int k = stack.back();
            stack.pop_back();
            reached[size_t(k)] = true;
            for (int c : m_.nodes[size_t(k)].children) stack.push_back(c);
        }
        for (size_t k = 0; k < m_.nodes.size(); ++k) {
            const Node &n = m_.nodes[k];
            if (!reached[k] || n.mesh < 0 || mesh_primitives_[size_t(n.mesh)].empty()) continue;
            Draw d{int(k), mesh_primitives_[size_t(n.mesh)], n.skin};
            for (uint32_t p : d.primitives) {
                const int mo = m_.primitives[p].morph;
                if (mo < 0) continue;
                if (m_.morphs[size_t(mo)].node < 0) m_.morphs[size_t(mo)].node = int(k);
                else if (m_.morphs[size_t(mo)].node != int(k))
                    warn("mesh " + std::to_string(n.mesh) + " has morph targets and is drawn by nodes " +
                         std::to_string(m_.morphs[size_t(mo)].node) + " and " + str(k) +
                         "; every node draws it with node " + std::to_string(m_.morphs[size_t(mo)].node) +
                         "'s weights");
            }
            if (n.skin >= 0) {
                const Skin &s = m_.skins[size_t(n.skin)];
                for (uint32_t p : d.primitives) {
                    const Primitive &prim = m_.primitives[p];
                    if (!prim.skinned) continue;
                    for (uint32_t i = prim.first_vertex; i < prim.first_vertex + prim.vertex_count; ++i)
                        for (int c = 0; c < 4; ++c)
                            if (m_.skinning[i].weights[c] > 0 && m_.skinning[i].joints[c] >= s.joints.size())
                                fail("mesh " + std::to_string(n.mesh) + ": JOINTS_0 value " +
                                     std::to_string(m_.skinning[i].joints[c]) + " is past skin " +
                                     std::to_string(n.skin) + "'s " + str(s.joints.size()) + " joints (node " + str(k) +
                                     ")");
                }
                if (skinned_by_.size() < m_.primitives.size()) skinned_by_.resize(m_.primitives.size(), -1);
                for (uint32_t p : d.primitives)
                    if (m_.primitives[p].skinned) {
                        if (skinned_by_[p] >= 0 && skinned_by_[p] != n.skin)
                            fail("mesh " + std::to_string(n.mesh) + " is skinned by skins " +
                                 std::to_string(skinned_by_[p]) + " and " + std::to_string(n.skin) +
                                 "; one skin per mesh is supported");
                        skinned_by_[p] = n.skin;
                    }
            }
            m_.draws.push_back(std::move(d));
        }
        // A skinned primitive drawn without a skin keeps its rest pose.
        for (auto &p : m_.primitives)
            if (p.skinned && (skinned_by_.empty() || skinned_by_[size_t(&p - m_.primitives.data())] < 0))
                p.skinned = false;
    }

    struct Range {
        uint32_t first, count;
        bool skinned;
    };
    const std::string &name_;
    const tinygltf::Model &g_;
    const Limits &limits_;
    Model &m_;
    std::vector<std::vector<uint32_t>> mesh_primitives_;
    std::vector<size_t> mesh_targets_;                         // morph targets per mesh
    mutable std::map<int, std::vector<unsigned char>> sparse_; // sparse accessors' elements, by accessor
    bool quantized_ = false;                                   // KHR_mesh_quantization is required
    std::vector<Skinning> skin_buffer_;
    std::vector<Range> skinned_ranges_;
    std::vector<int> skinned_by_;
    size_t bad_normals_ = 0, bad_tangents_ = 0, bad_uvs_ = 0, bad_weights_ = 0, bad_colors_ = 0;
};

glm::mat4 local_matrix(const Node &n, const glm::vec3 &t, const glm::quat &r, const glm::vec3 &s) {
    if (n.has_matrix) return n.matrix;
    return glm::translate(glm::mat4(1.0f), t) * glm::mat4_cast(r) * glm::scale(glm::mat4(1.0f), s);
}

} // namespace

namespace {
Model load_unchecked(const std::string &name, const std::vector<unsigned char> &bytes, const Limits &limits,
                     const ReadFile &read_file, const DecodeImage &decode_image) {
    if (bytes.size() > limits.max_file_bytes)
        throw ModelError(name + ": " + str(bytes.size()) + " bytes is over the limit of " + str(limits.max_file_bytes) +
                         " (max_file_bytes)");
    if (bytes.empty()) throw ModelError(name + ": the file is empty");
    const bool glb = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
    if (glb) check_glb(name, bytes);
    std::vector<std::vector<unsigned char>> embedded;
    ReadFile no_files = [&](const std::string &uri, uint64_t) -> std::vector<unsigned char> {
        throw ModelError(name + ": external file '" + uri + "' cannot be read here");
    };
    tinygltf::Model g;
    Context ctx{&name, &limits, read_file ? &read_file : &no_files, &embedded, &g, {}};
    tinygltf::TinyGLTF loader;
    loader.SetFsCallbacks({fs_exists, fs_expand, fs_read, fs_write, &ctx});
    loader.SetImageLoader(keep_image_data, &ctx);
    std::string err, warn;
    bool ok = false;
    std::vector<int> fallbacks; // meshopt buffers without data
    try {
        std::vector<unsigned char> prepared;
        const std::vector<unsigned char> &in = prepare_compressed(bytes, glb, prepared, fallbacks) ? prepared : bytes;
        ok = glb ? loader.LoadBinaryFromMemory(&g, &err, &warn, in.data(), unsigned(in.size()), "")
                 : loader.LoadASCIIFromString(&g, &err, &warn, reinterpret_cast<const char *>(in.data()),
                                              unsigned(in.size()), "");
    } catch (const std::exception &e) {
        throw ModelError(name + ": the glTF parser failed: " + e.what());
    }
    if (!ctx.failure.empty())
        throw ModelError(ctx.failure.rfind(name, 0) == 0 ? ctx.failure : name + ": " + ctx.failure);
    // tinygltf can answer success with errors; either one refuses the file.
    auto tidy = [](std::string s) {
        while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
        for (char &c : s)
            if (c == '\n') c = ';';
        return s;
    };
    if (!ok || !err.empty())
        throw ModelError(
            name + ": not a valid glTF 2.0 file: " + (err.empty() ? std::string("the parser refused it") : tidy(err)));
    decode_meshopt(name, g, limits, fallbacks);
    decode_draco(name, g, limits);
    Model m;
    m.name = name;
    if (!warn.empty()) m.warnings.push_back(name + ": " + tidy(warn));
    Builder b(name, g, limits, m);
    b.embedded = std::move(embedded);
    b.read_file = ctx.read_file;
    b.decode_image = &decode_image;
    b.build();
    return m;
}
} // namespace

Model load_model(const std::string &name, const std::vector<unsigned char> &bytes, const Limits &limits,
                 const ReadFile &read_file, const DecodeImage &decode_image) {
    try {
        Model m = load_unchecked(name, bytes, limits, read_file, decode_image);
        for (auto &w : m.warnings) w = printable(w);
        return m;
    } catch (const ModelError &e) {
        throw ModelError(printable(e.what()));
    } catch (const std::bad_alloc &) {
        throw ModelError(printable(name) + ": out of memory while loading; lower the model's size or the limits");
    } catch (const std::exception &e) { // from the callers' callbacks or the parser
        throw ModelError(printable(name + ": " + e.what()));
    }
}

void sample_channel(const Channel &c, float at, float *out) {
    const size_t keys = c.times.size(), w = c.width;
    const bool cubic = c.interpolation == Channel::cubic;
    auto value = [&](size_t k) { return &c.values[(cubic ? 3 * k + 1 : k) * w]; };
    size_t k1 = size_t(std::upper_bound(c.times.begin(), c.times.end(), at) - c.times.begin());
    const size_t k0 = k1 == 0 ? 0 : k1 - 1;
    if (k1 >= keys) k1 = keys - 1;
    const float td = c.times[k1] - c.times[k0];
    if (c.interpolation == Channel::step || k1 == k0 || !(td > 0)) {
        std::copy(value(k0), value(k0) + w, out);
        return;
    }
    const float s = std::clamp((at - c.times[k0]) / td, 0.0f, 1.0f);
    if (cubic) {
        // glTF 2.0, Appendix C: p(s) = (2s^3 - 3s^2 + 1) v0 + td (s^3 - 2s^2 + s) b0
        //                              + (-2s^3 + 3s^2) v1 + td (s^3 - s^2) a1
        const float s2 = s * s, s3 = s2 * s;
        const float *v0 = value(k0), *b0 = v0 + w, *v1 = value(k1), *a1 = v1 - w;
        for (size_t e = 0; e < w; ++e)
            out[e] = (2 * s3 - 3 * s2 + 1) * v0[e] + td * (s3 - 2 * s2 + s) * b0[e] + (-2 * s3 + 3 * s2) * v1[e] +
                     td * (s3 - s2) * a1[e];
    } else if (c.path == Channel::rotation) {
        const float *a0 = value(k0), *a1 = value(k1);
        const glm::quat q = glm::slerp(glm::quat(a0[3], a0[0], a0[1], a0[2]), glm::quat(a1[3], a1[0], a1[1], a1[2]), s);
        out[0] = q.x, out[1] = q.y, out[2] = q.z, out[3] = q.w;
    } else {
        const float *a0 = value(k0), *a1 = value(k1);
        for (size_t e = 0; e < w; ++e) out[e] = a0[e] + (a1[e] - a0[e]) * s;
    }
    if (c.path == Channel::rotation) {
        const float len = std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2] + out[3] * out[3]);
        if (len > 0 && std::isfinite(len))
            for (int e = 0; e < 4; ++e) out[e] /= len;
        else out[0] = out[1] = out[2] = 0, out[3] = 1;
    }
}

namespace {
// The animation's local time: looped in double so hours of running keep the key search exact.
const Animation *playing(const Model &model, int animation, double time, float &at) {
    if (animation < 0 || size_t(animation) >= model.animations.size()) return nullptr;
    const Animation &a = model.animations[size_t(animation)];
    double local = 0.0;
    if (a.duration > 0) {
        local = std::fmod(time, double(a.duration));
        if (local < 0) local += a.duration;
    }
    at = float(local);
    return &a;
}
} // namespace

std::vector<std::vector<float>> pose_weights(const Model &model, int animation, double time) {
    std::vector<std::vector<float>> weights(model.nodes.size());
    for (size_t k = 0; k < model.nodes.size(); ++k) weights[k] = model.nodes[k].weights;
    float at = 0;
    if (const Animation *a = playing(model, animation, time, at))
        for (const Channel &c : a->channels)
            if (c.path == Channel::weights) sample_channel(c, at, weights[size_t(c.node)].data());
    return weights;
}

std::vector<glm::mat4> pose_nodes(const Model &model, int animation, double time) {
    const size_t n = model.nodes.size();
    std::vector<glm::vec3> t(n), s(n);
    std::vector<glm::quat> r(n);
    for (size_t k = 0; k < n; ++k)
        t[k] = model.nodes[k].translation, r[k] = model.nodes[k].rotation, s[k] = model.nodes[k].scale;
    float at = 0;
    if (const Animation *a = playing(model, animation, time, at))
        for (const Channel &c : a->channels) {
            float v[4];
            const size_t node = size_t(c.node);
            if (c.path == Channel::weights) continue;
            sample_channel(c, at, v);
            if (c.path == Channel::rotation) r[node] = glm::quat(v[3], v[0], v[1], v[2]);
            else (c.path == Channel::translation ? t[node] : s[node]) = glm::make_vec3(v);
        }
    std::vector<glm::mat4> world(n, glm::mat4(1.0f));
    std::vector<bool> done(n, false);
    // Parents first: walk from the roots (the hierarchy was checked to be a forest).
    std::vector<int> stack;
    for (size_t k = 0; k < n; ++k)
        if (model.nodes[k].parent < 0) stack.push_back(int(k));
    while (!stack.empty()) {
        const size_t k = size_t(stack.back());
        stack.pop_back();
        const Node &node = model.nodes[k];
        const glm::mat4 local = local_matrix(node, t[k], r[k], s[k]);
        world[k] = node.parent >= 0 ? world[size_t(node.parent)] * local : local;
        for (int c : node.children) stack.push_back(c);
    }
    return world;
}

void skin_vertices(const Model &model, const std::vector<glm::mat4> &world, std::vector<Vertex> &out,
                   const std::vector<std::vector<float>> *weights) {
    out = model.vertices;
    for (const Morph &mo : model.morphs) {
        if (mo.node < 0) continue; // drawn by no node
        const std::vector<float> &w = weights ? (*weights)[size_t(mo.node)] : model.nodes[size_t(mo.node)].weights;
        for (uint32_t t = 0; t < mo.targets && t < w.size(); ++t) {
            if (w[t] == 0.0f) continue;
            for (uint32_t j = 0; j < mo.count; ++j) {
                Vertex &v = out[mo.first_vertex + j];
                const glm::vec3 p = glm::make_vec3(v.position) + w[t] * mo.position[size_t(t) * mo.count + j];
                std::memcpy(v.position, glm::value_ptr(p), sizeof v.position);
                if (!mo.normal.empty()) {
                    const glm::vec3 nrm = glm::make_vec3(v.normal) + w[t] * mo.normal[size_t(t) * mo.count + j];
                    std::memcpy(v.normal, glm::value_ptr(nrm), sizeof v.normal);
                }
                if (!mo.tangent.empty()) {
                    const glm::vec3 tng = glm::make_vec3(v.tangent) + w[t] * mo.tangent[size_t(t) * mo.count + j];
                    std::memcpy(v.tangent, glm::value_ptr(tng), sizeof(float) * 3);
                }
            }
        }
    }
    if (model.skinning.empty()) return;
    std::vector<glm::mat4> joint;
    for (const Draw &d : model.draws) {
        if (d.skin < 0) continue;
        const Skin &s = model.skins[size_t(d.skin)];
        joint.resize(s.joints.size());
        for (size_t j = 0; j < s.joints.size(); ++j) joint[j] = world[size_t(s.joints[j])] * s.inverse_bind[j];
        for (uint32_t p : d.primitives) {
            const Primitive &prim = model.primitives[p];
            if (!prim.skinned) continue;
            for (uint32_t i = prim.first_vertex; i < prim.first_vertex + prim.vertex_count; ++i) {
                const Skinning &sk = model.skinning[i];
                glm::mat4 m(0.0f);
                for (int c = 0; c < 4; ++c)
                    if (sk.weights[c] > 0) m += sk.weights[c] * joint[sk.joints[c]];
                const Vertex v = out[i]; // morphed first, then skinned
                const glm::vec3 p3 = glm::vec3(m * glm::vec4(glm::make_vec3(v.position), 1.0f));
                const glm::vec3 n3 = glm::mat3(m) * glm::make_vec3(v.normal);
                const glm::vec3 t3 = glm::mat3(m) * glm::make_vec3(v.tangent);
                std::memcpy(out[i].position, glm::value_ptr(p3), sizeof out[i].position);
                std::memcpy(out[i].normal, glm::value_ptr(n3), sizeof out[i].normal);
                std::memcpy(out[i].tangent, glm::value_ptr(t3), sizeof(float) * 3);
            }
        }
    }
}

void generate_tangents(std::vector<Vertex> &vertices, uint32_t first, uint32_t count, const uint32_t *indices,
                       size_t index_count, int uv_set) {
    std::vector<glm::vec3> u_dir(count, glm::vec3(0.0f)), v_dir(count, glm::vec3(0.0f));
    auto uv = [&](uint32_t i) {
        return uv_set == 1 ? glm::make_vec2(vertices[i].uv1) : glm::make_vec2(vertices[i].uv);
    };
    for (size_t k = 0; k + 2 < index_count; k += 3) {
        const uint32_t i0 = indices[k], i1 = indices[k + 1], i2 = indices[k + 2];
        const glm::vec3 p0 = glm::make_vec3(vertices[i0].position);
        const glm::vec3 e1 = glm::make_vec3(vertices[i1].position) - p0,
                        e2 = glm::make_vec3(vertices[i2].position) - p0;
        const glm::vec2 d1 = uv(i1) - uv(i0), d2 = uv(i2) - uv(i0);
        const float det = d1.x * d2.y - d2.x * d1.y;
        if (!(std::abs(det) > 1e-20f) || !std::isfinite(det)) continue; // no UV area: no direction
        const glm::vec3 su = (e1 * d2.y - e2 * d1.y) / det, sv = (e2 * d1.x - e1 * d2.x) / det;
        if (!std::isfinite(su.x + su.y + su.z + sv.x + sv.y + sv.z)) continue;
        for (uint32_t i : {i0, i1, i2}) u_dir[i - first] += su, v_dir[i - first] += sv;
    }
    for (uint32_t j = 0; j < count; ++j) {
        Vertex &v = vertices[first + j];
        const glm::vec3 n = glm::make_vec3(v.normal);
        glm::vec3 t = u_dir[j] - n * glm::dot(n, u_dir[j]);
        float len = glm::length(t);
        if (!(len > 1e-20f) || !std::isfinite(len)) { // any direction perpendicular to the normal
            t = std::abs(n.x) < 0.9f ? glm::cross(n, glm::vec3(1, 0, 0)) : glm::cross(n, glm::vec3(0, 1, 0));
            len = glm::length(t);
            if (!(len > 1e-20f)) t = glm::vec3(1, 0, 0), len = 1.0f;
        }
        t /= len;
        // glTF's v runs down the image and the bitangent up it (the map's green).
        const float w = glm::dot(glm::cross(n, t), v_dir[j]) > 0.0f ? -1.0f : 1.0f;
        v.tangent[0] = t.x, v.tangent[1] = t.y, v.tangent[2] = t.z, v.tangent[3] = w;
    }
}

bool model_bounds(const Model &model, const std::vector<glm::mat4> &world, const std::vector<Vertex> &vertices,
                  glm::vec3 &lo, glm::vec3 &hi) {
    lo = glm::vec3(INFINITY), hi = glm::vec3(-INFINITY);
    bool any = false;
    for (const Draw &d : model.draws)
        for (uint32_t p : d.primitives) {
            const Primitive &prim = model.primitives[p];
            if ((prim.skinned && d.skin >= 0) || prim.morph >= 0) {
                // Posed vertices: skinned ones in model space, morphed ones in their mesh's.
                const glm::mat4 m = prim.skinned && d.skin >= 0 ? glm::mat4(1.0f) : world[size_t(d.node)];
                for (uint32_t i = prim.first_vertex; i < prim.first_vertex + prim.vertex_count; ++i) {
                    const glm::vec3 w = glm::vec3(m * glm::vec4(glm::make_vec3(vertices[i].position), 1.0f));
                    lo = glm::min(lo, w), hi = glm::max(hi, w);
                }
            } else {
                const glm::mat4 &m = world[size_t(d.node)];
                for (int c = 0; c < 8; ++c) {
                    const glm::vec3 corner((c & 1) ? prim.hi.x : prim.lo.x, (c & 2) ? prim.hi.y : prim.lo.y,
                                           (c & 4) ? prim.hi.z : prim.lo.z);
                    const glm::vec3 w = glm::vec3(m * glm::vec4(corner, 1.0f));
                    lo = glm::min(lo, w), hi = glm::max(hi, w);
                }
            }
            any = true;
        }
    return any && std::isfinite(lo.x) && std::isfinite(hi.x) && std::isfinite(lo.y) && std::isfinite(hi.y) &&
           std::isfinite(lo.z) && std::isfinite(hi.z);
}

} // namespace models

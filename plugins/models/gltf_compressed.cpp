// Compressed geometry through Debian's decoders: the payload's own header is trusted for
// nothing; what it decodes to must match the accessors the file declares.
#include "gltf_compressed.hpp"

#include <draco/compression/decode.h>
#include <meshoptimizer.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>

#include "tiny_gltf_config.hpp"

namespace models {
namespace {

std::string str(uint64_t v) { return std::to_string(v); }

// A new buffer holding `bytes`, and a buffer view over all of it; returns the view's index.
int append_view(tinygltf::Model &g, std::vector<unsigned char> bytes) {
    tinygltf::BufferView view;
    view.buffer = int(g.buffers.size());
    view.byteOffset = 0;
    view.byteLength = bytes.size();
    g.buffers.emplace_back();
    g.buffers.back().data = std::move(bytes);
    g.bufferViews.push_back(view);
    return int(g.bufferViews.size()) - 1;
}

// One attribute's values, converted by draco to the accessor's component type.
template <typename T>
bool convert(const draco::PointAttribute &a, const draco::Mesh &mesh, int components, unsigned char *out) {
    T value[4];
    for (uint32_t i = 0; i < mesh.num_points(); ++i) {
        const draco::AttributeValueIndex v = a.mapped_index(draco::PointIndex(i));
        if (v.value() >= a.size() || !a.ConvertValue<T>(v, int8_t(components), value)) return false;
        std::memcpy(out + size_t(i) * components * sizeof(T), value, components * sizeof(T));
    }
    return true;
}

// The counts a Draco mesh payload declares before its data (KHR_draco_mesh_compression's
// bitstream 2.2: header, optional metadata, connectivity header). libdraco sizes its buffers by
// them while decoding, so they are read and bounded first. Returns "" or what is wrong.
struct DracoCounts {
    uint64_t points = 0, faces = 0;
};
std::string draco_counts(const unsigned char *data, size_t size, DracoCounts &out) {
    size_t at = 0;
    bool short_read = false;
    auto u8 = [&]() -> uint32_t {
        if (at >= size) return short_read = true, 0;
        return data[at++];
    };
    auto var32 = [&]() { // LEB128, at most 5 bytes
        uint64_t v = 0;
        for (int shift = 0; shift < 35; shift += 7) {
            const uint32_t b = u8();
            v |= uint64_t(b & 0x7f) << shift;
            if (!(b & 0x80)) break;
        }
        return v;
    };
    auto skip = [&](size_t n) {
        if (n > size - std::min(at, size)) short_read = true;
        at = std::min(size, at + n);
    };
    if (size < 11 || std::memcmp(data, "DRACO", 5) != 0) return "does not begin with a Draco header";
    at = 5;
    const uint32_t major = u8(), minor = u8(), type = u8(), method = u8();
    const uint32_t flags_low = u8(), flags = flags_low | (u8() << 8);
    if (major != 2 || minor != 2)
        return "has Draco bitstream version " + str(major) + "." + str(minor) +
               " (KHR_draco_mesh_compression payloads are version 2.2)";
    if (type != 1) return "is not a Draco triangle mesh (encoder type " + str(type) + ")";
    if (flags & 0x8000) { // metadata: attribute records then the file's, each a tree of name/value pairs
        std::function<void(int)> element = [&](int depth) {
            if (depth > 32 || short_read) return void(short_read = true);
            const uint64_t entries = var32();
            for (uint64_t e = 0; e < entries && !short_read; ++e) skip(u8()), skip(u8());
            const uint64_t children = var32();
            for (uint64_t c = 0; c < children && !short_read; ++c) skip(u8()), element(depth + 1);
        };
        const uint64_t records = var32();
        for (uint64_t r = 0; r < records && !short_read; ++r) var32(), element(0);
        element(0);
    }
    if (method == 0) { // sequential
        out.faces = var32();
        out.points = var32();
    } else if (method == 1) { // edgebreaker: seams add points, at most one per split symbol
        u8();                 // traversal
        const uint64_t vertices = var32();
        out.faces = var32();
        u8();    // attribute data
        var32(); // symbols
        out.points = vertices + var32();
    } else {
        return "has an unknown Draco encoding method " + str(method);
    }
    if (short_read) return "ends inside its Draco header";
    return "";
}

class Draco {
public:
    Draco(const std::string &name, tinygltf::Model &g, const Limits &limits) : name_(name), g_(g), limits_(limits) {}

    void run() {
        // The vertex limit, from the accessors' counts, before any payload is decoded.
        uint64_t vertices = 0;
        for (size_t m = 0; m < g_.meshes.size(); ++m)
            for (size_t p = 0; p < g_.meshes[m].primitives.size(); ++p) {
                const auto &prim = g_.meshes[m].primitives[p];
                if (!prim.extensions.count("KHR_draco_mesh_compression")) continue;
                const auto it = prim.attributes.find("POSITION");
                if (it != prim.attributes.end() && it->second >= 0 && size_t(it->second) < g_.accessors.size())
                    vertices += g_.accessors[size_t(it->second)].count;
                if (vertices > limits_.max_vertices)
                    fail(m, p,
                         "the model's Draco primitives have more than " + str(limits_.max_vertices) +
                             " vertices (max_vertices); raise the limit or simplify the model");
            }
        for (size_t m = 0; m < g_.meshes.size(); ++m)
            for (size_t p = 0; p < g_.meshes[m].primitives.size(); ++p)
                if (g_.meshes[m].primitives[p].extensions.count("KHR_draco_mesh_compression")) primitive(m, p);
    }

private:
    [[noreturn]] void fail(size_t m, size_t p, const std::string &what) const {
        throw ModelError(name_ + ": mesh " + str(m) + " primitive " + str(p) + " KHR_draco_mesh_compression: " + what);
    }

    tinygltf::Accessor &accessor(size_t m, size_t p, int index, const std::string &use) {
        if (index < 0 || size_t(index) >= g_.accessors.size())
            fail(m, p,
                 use + ": accessor " + std::to_string(index) + " does not exist (" + str(g_.accessors.size()) +
                     " accessors)");
        return g_.accessors[size_t(index)];
    }

    void primitive(size_t m, size_t p) {
        tinygltf::Primitive &prim = g_.meshes[m].primitives[p];
        const tinygltf::Value &ext = prim.extensions.at("KHR_draco_mesh_compression");
        if (!ext.IsObject() || !ext.Has("bufferView") || !ext.Get("bufferView").IsInt())
            fail(m, p, "has no integer bufferView");
        if (!ext.Has("attributes") || !ext.Get("attributes").IsObject()) fail(m, p, "has no attributes object");
        if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1)
            fail(m, p,
                 "mode " + std::to_string(prim.mode) + " is not TRIANGLES (Draco meshes decode to triangle lists)");
        const int view = ext.Get("bufferView").GetNumberAsInt();
        if (view < 0 || size_t(view) >= g_.bufferViews.size())
            fail(m, p,
                 "bufferView " + std::to_string(view) + " does not exist (" + str(g_.bufferViews.size()) +
                     " buffer views)");
        const tinygltf::BufferView &bv = g_.bufferViews[size_t(view)];
        if (bv.buffer < 0 || size_t(bv.buffer) >= g_.buffers.size())
            fail(m, p, "bufferView " + std::to_string(view) + "'s buffer does not exist");
        const auto &data = g_.buffers[size_t(bv.buffer)].data;
        if (bv.byteOffset > data.size() || bv.byteLength > data.size() - bv.byteOffset)
            fail(m, p,
                 "bufferView " + std::to_string(view) + " runs past its buffer of " + str(data.size()) + " bytes");

        DracoCounts counts;
        const std::string payload =
            "the payload in bufferView " + std::to_string(view) + " (" + str(bv.byteLength) + " bytes) ";
        const std::string header = draco_counts(data.data() + bv.byteOffset, bv.byteLength, counts);
        if (!header.empty()) fail(m, p, payload + header);
        declared_points_ += counts.points;
        if (declared_points_ > limits_.max_vertices)
            fail(m, p,
                 payload + "declares " + str(counts.points) +
                     " points, which takes the model's Draco primitives over " + str(limits_.max_vertices) +
                     " vertices (max_vertices)");
        if (counts.faces > limits_.max_file_bytes / 12)
            fail(m, p,
                 payload + "declares " + str(counts.faces) + " triangles, whose indices are over max_file_bytes (" +
                     str(limits_.max_file_bytes) + ")");
        if (prim.indices >= 0 && size_t(prim.indices) < g_.accessors.size() &&
            g_.accessors[size_t(prim.indices)].count != counts.faces * 3)
            fail(m, p,
                 payload + "declares " + str(counts.faces) + " triangles but the indices accessor " +
                     std::to_string(prim.indices) + " has " + str(g_.accessors[size_t(prim.indices)].count) +
                     " elements");

        draco::DecoderBuffer in;
        in.Init(reinterpret_cast<const char *>(data.data() + bv.byteOffset), bv.byteLength);
        draco::Decoder decoder;
        auto decoded = decoder.DecodeMeshFromBuffer(&in);
        if (!decoded.ok())
            fail(m, p,
                 "the payload in bufferView " + std::to_string(view) + " (" + str(bv.byteLength) +
                     " bytes) does not decode: " + decoded.status().error_msg_string());
        const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
        if (!mesh) fail(m, p, "the payload in bufferView " + std::to_string(view) + " decodes to no mesh");

        const tinygltf::Value &attributes = ext.Get("attributes");
        for (const std::string &semantic : attributes.Keys()) {
            const std::string use = "attribute " + semantic;
            const auto it = prim.attributes.find(semantic);
            if (it == prim.attributes.end()) fail(m, p, use + " is compressed but not an attribute of the primitive");
            if (!attributes.Get(semantic).IsInt()) fail(m, p, use + ": the Draco attribute id is not an integer");
            const int id = attributes.Get(semantic).GetNumberAsInt();
            const draco::PointAttribute *a = id < 0 ? nullptr : mesh->GetAttributeByUniqueId(uint32_t(id));
            if (!a) fail(m, p, use + ": the payload has no attribute with id " + std::to_string(id));
            tinygltf::Accessor &acc = accessor(m, p, it->second, use);
            if (acc.count != mesh->num_points())
                fail(m, p,
                     use + ": accessor " + std::to_string(it->second) + " has " + str(acc.count) +
                         " elements but the payload decodes " + str(mesh->num_points()) + " points");
            const int components = tinygltf::GetNumComponentsInType(uint32_t(acc.type)),
                      bytes = component_bytes(acc.componentType);
            if (components < 1 || components > 4 || bytes == 0)
                fail(m, p,
                     use + ": accessor " + std::to_string(it->second) +
                         " is not a SCALAR or VECn of a glTF component type");
            if (a->num_components() != components)
                fail(m, p,
                     use + ": Draco attribute " + std::to_string(id) + " has " + std::to_string(a->num_components()) +
                         " components but accessor " + std::to_string(it->second) + " has " +
                         std::to_string(components));
            std::vector<unsigned char> out(size_t(acc.count) * size_t(components) * size_t(bytes));
            bool ok = false;
            switch (acc.componentType) {
            case TINYGLTF_COMPONENT_TYPE_FLOAT: ok = convert<float>(*a, *mesh, components, out.data()); break;
            case TINYGLTF_COMPONENT_TYPE_BYTE: ok = convert<int8_t>(*a, *mesh, components, out.data()); break;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: ok = convert<uint8_t>(*a, *mesh, components, out.data()); break;
            case TINYGLTF_COMPONENT_TYPE_SHORT: ok = convert<int16_t>(*a, *mesh, components, out.data()); break;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
                ok = convert<uint16_t>(*a, *mesh, components, out.data());
                break;
            default: ok = convert<uint32_t>(*a, *mesh, components, out.data()); break;
            }
            if (!ok)
                fail(m, p,
                     use + ": Draco attribute " + std::to_string(id) + "'s values do not convert to accessor " +
                         std::to_string(it->second) + "'s type");
            acc.bufferView = append_view(g_, std::move(out));
            acc.byteOffset = 0;
        }
        if (prim.indices >= 0) {
            tinygltf::Accessor &acc = accessor(m, p, prim.indices, "indices");
            if (acc.count != uint64_t(mesh->num_faces()) * 3)
                fail(m, p,
                     "indices: accessor " + std::to_string(prim.indices) + " has " + str(acc.count) +
                         " elements but the payload decodes " + str(mesh->num_faces()) + " triangles");
            std::vector<unsigned char> out(size_t(acc.count) * 4);
            for (uint32_t f = 0; f < mesh->num_faces(); ++f)
                for (int c = 0; c < 3; ++c) {
                    const uint32_t index = mesh->face(draco::FaceIndex(f))[c].value();
                    std::memcpy(out.data() + (size_t(f) * 3 + size_t(c)) * 4, &index, 4);
                }
            acc.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
            acc.bufferView = append_view(g_, std::move(out));
            acc.byteOffset = 0;
        } else {
            fail(m, p, "has no indices accessor (a Draco mesh is indexed triangles)");
        }
    }

    const std::string &name_;
    tinygltf::Model &g_;
    const Limits &limits_;
    uint64_t declared_points_ = 0; // over the Draco primitives decoded so far
};

} // namespace

bool prepare_compressed(const std::vector<unsigned char> &bytes, bool glb, std::vector<unsigned char> &out,
                        std::vector<int> &fallbacks) {
    auto u32 = [&](size_t at) {
        uint32_t v;
        std::memcpy(&v, bytes.data() + at, 4);
        return v;
    };
    // check_glb has checked the header and that chunk 0 is the JSON, inside the file.
    const size_t json_at = glb ? 20 : 0, json_size = glb ? u32(12) : bytes.size();
    const char *json_text = reinterpret_cast<const char *>(bytes.data() + json_at);
    const std::string_view text(json_text, json_size);
    if (text.find("KHR_draco_mesh_compression") == std::string_view::npos &&
        text.find("EXT_meshopt_compression") == std::string_view::npos)
        return false;
    nlohmann::json doc = nlohmann::json::parse(text, nullptr, false);
    if (doc.is_discarded() || !doc.is_object()) return false;
    bool changed = false;
    auto at = [](const nlohmann::json &o, const char *key) -> const nlohmann::json * {
        const auto it = o.is_object() ? o.find(key) : o.end();
        return o.is_object() && it != o.end() ? &*it : nullptr;
    };
    nlohmann::json *accessors = doc.contains("accessors") && doc["accessors"].is_array() ? &doc["accessors"] : nullptr;
    if (const auto *meshes = at(doc, "meshes"); meshes && meshes->is_array() && accessors)
        for (const auto &mesh : *meshes)
            if (const auto *prims = at(mesh, "primitives"); prims && prims->is_array())
                for (const auto &prim : *prims) {
                    const auto *ext = at(prim, "extensions");
                    const auto *draco = ext ? at(*ext, "KHR_draco_mesh_compression") : nullptr;
                    const auto *view = draco ? at(*draco, "bufferView") : nullptr;
                    const auto *indices = at(prim, "indices");
                    if (!view || !view->is_number_unsigned() || !indices || !indices->is_number_unsigned()) continue;
                    const size_t i = indices->get<size_t>();
                    if (i < accessors->size() && (*accessors)[i].is_object() && !(*accessors)[i].contains("bufferView"))
                        (*accessors)[i]["bufferView"] = *view, changed = true;
                }
    if (auto *buffers = doc.contains("buffers") && doc["buffers"].is_array() ? &doc["buffers"] : nullptr)
        for (size_t k = glb ? 1 : 0; k < buffers->size(); ++k) {
            nlohmann::json &b = (*buffers)[k];
            const auto *ext = at(b, "extensions");
            const auto *meshopt = ext ? at(*ext, "EXT_meshopt_compression") : nullptr;
            const auto *fallback = meshopt ? at(*meshopt, "fallback") : nullptr;
            if (!fallback || *fallback != true || b.contains("uri")) continue;
            b["uri"] = "data:application/octet-stream;base64,AA==";
            b["byteLength"] = 1;
            fallbacks.push_back(int(k));
            changed = true;
        }
    if (!changed) return false;
    std::string json = doc.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    if (!glb) {
        out.assign(json.begin(), json.end());
        return true;
    }
    json.append((4 - json.size() % 4) % 4, ' ');
    const size_t rest = 20 + json_size;
    out.resize(20);
    auto put = [&](size_t where, uint32_t v) { std::memcpy(out.data() + where, &v, 4); };
    std::memcpy(out.data(), bytes.data(), 8); // magic, version
    put(8, uint32_t(20 + json.size() + (bytes.size() - rest)));
    put(12, uint32_t(json.size()));
    put(16, 0x4E4F534Au);
    out.insert(out.end(), json.begin(), json.end());
    out.insert(out.end(), bytes.begin() + std::ptrdiff_t(rest), bytes.end());
    return true;
}

void decode_draco(const std::string &name, tinygltf::Model &g, const Limits &limits) { Draco(name, g, limits).run(); }

void decode_meshopt(const std::string &name, tinygltf::Model &g, const Limits &limits,
                    const std::vector<int> &fallbacks) {
    struct Stream {
        size_t view, buffer, offset, length, stride, count;
        std::string mode, filter;
    };
    std::vector<Stream> streams;
    uint64_t decoded = 0;
    for (size_t k = 0; k < g.bufferViews.size(); ++k) {
        const auto it = g.bufferViews[k].extensions.find("EXT_meshopt_compression");
        const std::string at = name + ": bufferView " + str(k) + " EXT_meshopt_compression: ";
        if (it == g.bufferViews[k].extensions.end()) {
            const int b = g.bufferViews[k].buffer;
            if (std::find(fallbacks.begin(), fallbacks.end(), b) != fallbacks.end())
                throw ModelError(
                    name + ": bufferView " + str(k) + " lies in buffer " + std::to_string(b) +
                    ", a fallback buffer without data, but has no EXT_meshopt_compression to decode it from");
            continue;
        }
        const tinygltf::Value &e = it->second;
        auto number = [&](const char *key, bool required, size_t otherwise) -> size_t {
            if (!e.Has(key)) {
                if (required) throw ModelError(at + "has no " + key);
                return otherwise;
            }
            const tinygltf::Value &v = e.Get(key);
            if (!v.IsNumber() || v.GetNumberAsDouble() < 0 || v.GetNumberAsDouble() > 9.0e15 ||
                v.GetNumberAsDouble() != std::floor(v.GetNumberAsDouble()))
                throw ModelError(at + key + " is not a non-negative integer");
            return size_t(v.GetNumberAsDouble());
        };
        auto text = [&](const char *key, const char *otherwise) {
            if (!e.Has(key)) return std::string(otherwise);
            if (!e.Get(key).IsString()) throw ModelError(at + key + " is not a string");
            return e.Get(key).Get<std::string>();
        };
        if (!e.IsObject()) throw ModelError(at + "is not an object");
        Stream s{k,
                 number("buffer", true, 0),
                 number("byteOffset", false, 0),
                 number("byteLength", true, 0),
                 number("byteStride", true, 0),
                 number("count", true, 0),
                 text("mode", ""),
                 text("filter", "NONE")};
        if (s.buffer >= g.buffers.size() ||
            std::find(fallbacks.begin(), fallbacks.end(), int(s.buffer)) != fallbacks.end())
            throw ModelError(at + "buffer " + str(s.buffer) +
                             (s.buffer >= g.buffers.size() ? " does not exist" : " is a fallback buffer without data"));
        const size_t have = g.buffers[s.buffer].data.size();
        if (s.offset > have || s.length > have - s.offset)
            throw ModelError(at + "bytes " + str(s.offset) + ".." + str(uint64_t(s.offset) + s.length) +
                             " run past buffer " + str(s.buffer) + " of " + str(have) + " bytes");
        if (s.mode == "ATTRIBUTES") {
            if (s.stride == 0 || s.stride > 256 || s.stride % 4 != 0)
                throw ModelError(at + "byteStride " + str(s.stride) + " is not a multiple of 4 in 4..256 (ATTRIBUTES)");
        } else if (s.mode == "TRIANGLES" || s.mode == "INDICES") {
            if (s.stride != 2 && s.stride != 4)
                throw ModelError(at + "byteStride " + str(s.stride) + " is not 2 or 4 (" + s.mode + ")");
            if (s.mode == "TRIANGLES" && s.count % 3 != 0)
                throw ModelError(at + "count " + str(s.count) + " is not a multiple of 3 (TRIANGLES)");
        } else {
            throw ModelError(at + "mode '" + s.mode + "' is not ATTRIBUTES, TRIANGLES or INDICES");
        }
        const bool stride_ok = s.filter == "NONE" || (s.filter == "OCTAHEDRAL" && (s.stride == 4 || s.stride == 8)) ||
                               (s.filter == "QUATERNION" && s.stride == 8) ||
                               (s.filter == "EXPONENTIAL" && s.stride % 4 == 0);
        if (s.filter != "NONE" && s.filter != "OCTAHEDRAL" && s.filter != "QUATERNION" && s.filter != "EXPONENTIAL")
            throw ModelError(at + "filter '" + s.filter + "' is not NONE, OCTAHEDRAL, QUATERNION or EXPONENTIAL");
        if (!stride_ok || (s.filter != "NONE" && s.mode != "ATTRIBUTES"))
            throw ModelError(at + "filter " + s.filter + " does not apply to " + s.mode + " data of byteStride " +
                             str(s.stride));
        if (s.count > limits.max_file_bytes / s.stride ||
            (decoded += uint64_t(s.count) * s.stride) > limits.max_file_bytes)
            throw ModelError(at + "the decoded views are over the limit of " + str(limits.max_file_bytes) +
                             " bytes (max_file_bytes)");
        if (g.bufferViews[k].byteLength > s.count * s.stride)
            throw ModelError(at + "the view's byteLength " + str(g.bufferViews[k].byteLength) + " is more than the " +
                             str(s.count * s.stride) + " bytes its data decodes to (count x byteStride)");
        streams.push_back(s);
    }
    for (const Stream &s : streams) {
        std::vector<unsigned char> out(s.count * s.stride);
        const unsigned char *in = g.buffers[s.buffer].data.data() + s.offset;
        const int rc = s.mode == "ATTRIBUTES" ? meshopt_decodeVertexBuffer(out.data(), s.count, s.stride, in, s.length)
                       : s.mode == "TRIANGLES"
                           ? meshopt_decodeIndexBuffer(out.data(), s.count, s.stride, in, s.length)
                           : meshopt_decodeIndexSequence(out.data(), s.count, s.stride, in, s.length);
        if (rc != 0)
            throw ModelError(name + ": bufferView " + str(s.view) + " EXT_meshopt_compression: the " + s.mode +
                             " data (" + str(s.length) + " bytes from byte " + str(s.offset) + " of buffer " +
                             str(s.buffer) + ") does not decode (meshoptimizer error " + std::to_string(rc) +
                             "); the data is corrupt or truncated");
        if (s.filter == "OCTAHEDRAL") meshopt_decodeFilterOct(out.data(), s.count, s.stride);
        else if (s.filter == "QUATERNION") meshopt_decodeFilterQuat(out.data(), s.count, s.stride);
        else if (s.filter == "EXPONENTIAL") meshopt_decodeFilterExp(out.data(), s.count, s.stride);
        tinygltf::BufferView &bv = g.bufferViews[s.view];
        bv.buffer = int(g.buffers.size());
        bv.byteOffset = 0;
        g.buffers.emplace_back();
        g.buffers.back().data = std::move(out);
    }
}

} // namespace models

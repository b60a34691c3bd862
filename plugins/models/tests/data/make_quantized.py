# Writes BoxTextured_quantized.gltf, a KHR_mesh_quantization copy of scenes/models/BoxTextured
# (run from this folder: python3 make_quantized.py ../../../../scenes/models/BoxTextured/BoxTextured.gltf),
# as gltfpack's rules quantize: POSITION as normalized SHORT over the mesh's extent, undone by a
# scale on a node of its own; NORMAL as normalized BYTE (padded to 4 bytes); TEXCOORD_0 as
# unnormalized UNSIGNED_SHORT, u * 4096, undone by the texture's KHR_texture_transform scale.
# ModelsGLTest.QuantizedCopyDrawsLikeTheOriginal compares the two renders.
import base64, json, struct, sys

src = json.load(open(sys.argv[1]))
uri = src["buffers"][0]["uri"]
data = base64.b64decode(uri[uri.index(",") + 1:])

def read(index):
    a = src["accessors"][index]
    v = src["bufferViews"][a["bufferView"]]
    n = {"SCALAR": 1, "VEC2": 2, "VEC3": 3}[a["type"]]
    fmt = {5126: "f", 5123: "H"}[a["componentType"]]
    size = struct.calcsize(fmt) * n
    stride = v.get("byteStride", size)
    at = v.get("byteOffset", 0) + a.get("byteOffset", 0)
    return [struct.unpack_from("<%d%s" % (n, fmt), data, at + i * stride) for i in range(a["count"])]

prim = src["meshes"][0]["primitives"][0]
pos, nor, uv, idx = (read(prim["attributes"]["POSITION"]), read(prim["attributes"]["NORMAL"]),
                     read(prim["attributes"]["TEXCOORD_0"]), read(prim["indices"]))
extent = max(abs(c) for p in pos for c in p)
qpos = b"".join(struct.pack("<3hxx", *(round(c / extent * 32767) for c in p)) for p in pos)
qnor = b"".join(struct.pack("<3bx", *(round(c * 127) for c in n)) for n in nor)
uv_scale = 4096
quv = b"".join(struct.pack("<2H", *(round(c * uv_scale) for c in t)) for t in uv)
qidx = b"".join(struct.pack("<H", i[0]) for i in idx)
out = b""
views = []
for part, stride in ((qpos, 8), (qnor, 4), (quv, 4), (qidx, None)):
    view = {"buffer": 0, "byteOffset": len(out), "byteLength": len(part)}
    if stride: view["byteStride"] = stride
    views.append(view)
    out += part + b"\0" * (-len(part) % 4)
n = len(pos)
doc = dict(src)
doc["asset"] = dict(src["asset"], generator="plugins/models/tests/data/make_quantized.py")
doc["extensionsUsed"] = ["KHR_mesh_quantization", "KHR_texture_transform"]
doc["extensionsRequired"] = ["KHR_mesh_quantization", "KHR_texture_transform"]
doc["buffers"] = [{"byteLength": len(out), "uri": "data:application/octet-stream;base64," + base64.b64encode(out).decode()}]
doc["bufferViews"] = views
doc["accessors"] = [
    {"bufferView": 0, "componentType": 5122, "normalized": True, "count": n, "type": "VEC3",
     "min": [round(min(p[k] for p in pos) / extent * 32767) for k in range(3)], "max": [round(max(p[k] for p in pos) / extent * 32767) for k in range(3)]},
    {"bufferView": 1, "componentType": 5120, "normalized": True, "count": n, "type": "VEC3"},
    {"bufferView": 2, "componentType": 5123, "count": n, "type": "VEC2"},
    {"bufferView": 3, "componentType": 5123, "count": len(idx), "type": "SCALAR"}]
doc["meshes"] = [{"primitives": [dict(prim, attributes={"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, indices=3)]}]
# The mesh moves to a child node that undoes the position quantization.
nodes = [dict(node) for node in src["nodes"]]
for node in nodes:
    if node.get("mesh") == 0:
        del node["mesh"]
        node["children"] = node.get("children", []) + [len(nodes)]
nodes.append({"mesh": 0, "scale": [extent] * 3})
doc["nodes"] = nodes
materials = json.loads(json.dumps(src["materials"]))
for m in materials:
    info = m["pbrMetallicRoughness"]["baseColorTexture"]
    info["extensions"] = {"KHR_texture_transform": {"scale": [1 / uv_scale, 1 / uv_scale]}}
doc["materials"] = materials
with open("BoxTextured_quantized.gltf", "w") as f:
    json.dump(doc, f, indent=1)
    f.write("\n")

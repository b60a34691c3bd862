# Writes blend.gltf (run from this folder: python3 make_blend.py): unit quads 1.6 x 1.6 facing +z,
# centred at y = 0.8: an opaque red one at x = 0, z = -1; two alphaMode BLEND ones over it, green
# (alpha 0.5) at z = 0 and blue (alpha 0.5) at z = 1, listed front first so that drawing in file
# order gives the wrong result; an opaque white one at x = 3 to measure the light. Drawn back to
# front over the red, the stack's centre is light * (0.25, 0.25, 0.5); front to back it would be
# light * (0.25, 0.5, 0.25), blending off pure blue.
import base64, json, struct

positions = struct.pack('<12f', -0.8, 0, 0, 0.8, 0, 0, 0.8, 1.6, 0, -0.8, 1.6, 0)
normals = struct.pack('<12f', *([0, 0, 1] * 4))
indices = struct.pack('<6H', 0, 1, 2, 0, 2, 3)
data = positions + normals + indices
views = [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 48},
         {"buffer": 0, "byteOffset": 96, "byteLength": 12}]
acc = [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-0.8, 0, 0], "max": [0.8, 1.6, 0]},
       {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
       {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}]
def material(color, mode):
    return {"pbrMetallicRoughness": {"baseColorFactor": color}, "alphaMode": mode}
materials = [material([0, 0, 1, 0.5], "BLEND"), material([0, 1, 0, 0.5], "BLEND"), material([1, 0, 0, 1], "OPAQUE"),
             material([1, 1, 1, 1], "OPAQUE")]
meshes = [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2, "material": k}]} for k in range(4)]
nodes = [{"mesh": 0, "translation": [0, 0, 1]}, {"mesh": 1, "translation": [0, 0, 0]}, {"mesh": 2, "translation": [0, 0, -1]},
         {"mesh": 3, "translation": [3, 0, 0]}]
doc = {"asset": {"version": "2.0", "generator": "plugins/models/tests/data/make_blend.py"},
       "scene": 0, "scenes": [{"nodes": [0, 1, 2, 3]}], "nodes": nodes, "meshes": meshes, "materials": materials,
       "accessors": acc, "bufferViews": views,
       "buffers": [{"byteLength": len(data), "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}]}
with open("blend.gltf", "w") as f:
    json.dump(doc, f, indent=1)
    f.write("\n")

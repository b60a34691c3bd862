# Writes texture_transform.gltf (run from this folder: python3 make_texture_transform.py): four
# quads side by side, 1.6 wide and 1.6 tall, centred at x = -3, -1, 1, 3 on z = 0 facing +z, with
# uv (0,0) at the top left. The texture is 2x2 texels, red (top left), green (top right), blue
# (bottom left), white (bottom right), read NEAREST and CLAMP_TO_EDGE, so every texture
# coordinate names one colour. ModelsGLTest.TextureTransformAndVertexColoursGiveTheSpecsTexels
# checks the colours each quad must show:
#   0: KHR_texture_transform offset (0.5, 0.5), scale 0.5: the white quarter only;
#   1: offset (0.5, 0), rotation pi/2, scale 0.5: uv -> (0.5 - v/2, u/2), the red quarter only
#      (green if turned the other way or not at all);
#   2: texCoord 0 overridden by the extension's texCoord 1, TEXCOORD_1 = (0.25, 0.75): blue;
#   3: no texture, COLOR_0 (normalized unsigned bytes) magenta times a white base colour.
import base64, json, math, struct, zlib

def png(pixels, w, h):
    raw = b''.join(b'\0' + bytes(sum((pixels[y * w + x] for x in range(w)), ())) for y in range(h))
    def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
    return b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, 8, 6, 0, 0, 0)) + chunk(b'IDAT', zlib.compress(raw)) + chunk(b'IEND', b'')

image = png([(255, 0, 0, 255), (0, 255, 0, 255), (0, 0, 255, 255), (255, 255, 255, 255)], 2, 2)
positions = struct.pack('<12f', -0.8, 0, 0, 0.8, 0, 0, 0.8, 1.6, 0, -0.8, 1.6, 0)
normals = struct.pack('<12f', *([0, 0, 1] * 4))
uv0 = struct.pack('<8f', 0, 1, 1, 1, 1, 0, 0, 0)
uv1 = struct.pack('<8f', *([0.25, 0.75] * 4))
colors = bytes([255, 0, 255, 255] * 4)
indices = struct.pack('<6H', 0, 1, 2, 0, 2, 3) + b'\0\0'
parts = [positions, normals, uv0, uv1, colors, indices]
views, data = [], b''
for p in parts:
    views.append({"buffer": 0, "byteOffset": len(data), "byteLength": len(p)})
    data += p
views[-1]["byteLength"] = 12
acc = [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-0.8, 0, 0], "max": [0.8, 1.6, 0]},
       {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
       {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"},
       {"bufferView": 3, "componentType": 5126, "count": 4, "type": "VEC2"},
       {"bufferView": 4, "componentType": 5121, "normalized": True, "count": 4, "type": "VEC4"},
       {"bufferView": 5, "componentType": 5123, "count": 6, "type": "SCALAR"}]
def tex(ext, tex_coord=0):
    return {"index": 0, "texCoord": tex_coord, "extensions": {"KHR_texture_transform": ext}}
materials = [
    {"pbrMetallicRoughness": {"baseColorTexture": tex({"offset": [0.5, 0.5], "scale": [0.5, 0.5]})}},
    {"pbrMetallicRoughness": {"baseColorTexture": tex({"offset": [0.5, 0], "rotation": math.pi / 2, "scale": [0.5, 0.5]})}},
    {"pbrMetallicRoughness": {"baseColorTexture": tex({"texCoord": 1})}},
    {"pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1]}}]
base = {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}
meshes = [{"primitives": [{"attributes": base, "indices": 5, "material": 0}]},
          {"primitives": [{"attributes": base, "indices": 5, "material": 1}]},
          {"primitives": [{"attributes": dict(base, TEXCOORD_1=3), "indices": 5, "material": 2}]},
          {"primitives": [{"attributes": dict(base, COLOR_0=4), "indices": 5, "material": 3}]}]
doc = {"asset": {"version": "2.0", "generator": "plugins/models/tests/data/make_texture_transform.py"},
       "extensionsUsed": ["KHR_texture_transform"], "extensionsRequired": ["KHR_texture_transform"],
       "scene": 0, "scenes": [{"nodes": [0, 1, 2, 3]}],
       "nodes": [{"mesh": k, "translation": [-3 + 2 * k, 0, 0]} for k in range(4)],
       "meshes": meshes, "materials": materials, "accessors": acc, "bufferViews": views,
       "buffers": [{"byteLength": len(data), "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}],
       "samplers": [{"magFilter": 9728, "minFilter": 9728, "wrapS": 33071, "wrapT": 33071}],
       "textures": [{"source": 0, "sampler": 0}],
       "images": [{"uri": "data:image/png;base64," + base64.b64encode(image).decode()}]}
with open("texture_transform.gltf", "w") as f:
    json.dump(doc, f, indent=1)
    f.write("\n")

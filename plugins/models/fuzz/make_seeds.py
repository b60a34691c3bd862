# Writes the fuzzer's embedded-image seeds into the current folder: a triangle textured by a JPEG (the
# given file, e.g. tests/data/gltf/gltf-samples-2/InterpolationTest/glTF/l.jpg) and by a 4x4 PNG
# written here, each as a data URI in a .gltf and as a buffer view in a .glb.
# Run from plugins/models/fuzz/seeds: python3 ../make_seeds.py JPEG
import base64, json, struct, zlib, sys
jpeg = open(sys.argv[1], 'rb').read()
def png(w, h):
    raw = b''.join(b'\0' + b''.join(bytes([(x * 60) % 256, (y * 60) % 256, 128, 255]) for x in range(w)) for y in range(h))
    def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
    return b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, 8, 6, 0, 0, 0)) + chunk(b'IDAT', zlib.compress(raw)) + chunk(b'IEND', b'')
pngb = png(4, 4)
geo = struct.pack('<9f', 0, 0, 0, 1, 0, 0, 0, 1, 0) + struct.pack('<6f', 0, 0, 1, 0, 0, 1)
def doc(image, buffers, views):
    return {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
            "buffers": buffers, "bufferViews": views,
            "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                          {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"}],
            "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
            "textures": [{"source": 0}], "images": [image],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "material": 0}]}]}
for name, img, mime in (("jpeg", jpeg, "image/jpeg"), ("png", pngb, "image/png")):
    g = doc({"uri": "data:%s;base64,%s" % (mime, base64.b64encode(img).decode())},
            [{"byteLength": len(geo), "uri": "data:application/octet-stream;base64," + base64.b64encode(geo).decode()}],
            [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 24}])
    open("embedded_%s_uri.gltf" % name, "w").write(json.dumps(g))
    binary = geo + img
    binary += b'\0' * (-len(binary) % 4)
    g = doc({"bufferView": 2, "mimeType": mime}, [{"byteLength": len(binary)}],
            [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 24},
             {"buffer": 0, "byteOffset": 60, "byteLength": len(img)}])
    js = json.dumps(g).encode()
    js += b' ' * (-len(js) % 4)
    total = 12 + 8 + len(js) + 8 + len(binary)
    open("embedded_%s_view.glb" % name, "wb").write(b'glTF' + struct.pack('<II', 2, total) + struct.pack('<I', len(js)) + b'JSON' + js +
                                                    struct.pack('<I', len(binary)) + b'BIN\0' + binary)

#!/usr/bin/env python3
"""Writes spheres.gltf (run by hand; the models plugin's PBR golden draws it).

A 4 x 4 grid of unit-diameter UV spheres (24 x 16 segments, one shared mesh accessor set), base
colour (1.0, 0.78, 0.34): metallic 0, 1/3, 2/3, 1 from left to right, roughness 0.1, 0.4, 0.7,
1.0 from top to bottom, 1.25 apart in the xy plane, centred on the origin; and a fifth column,
one sphere, rough and non-metallic, dark (base 0.05) and emissive: emissiveFactor
(1, 0.35, 0.1) times KHR_materials_emissive_strength 2.
"""
import base64
import json
import math
import struct

SEGMENTS, RINGS, RADIUS = 24, 16, 0.5

positions, normals, uvs = [], [], []
for r in range(RINGS + 1):
    theta = math.pi * r / RINGS
    for s in range(SEGMENTS + 1):
        phi = 2 * math.pi * s / SEGMENTS
        n = (math.sin(theta) * math.cos(phi), math.cos(theta), -math.sin(theta) * math.sin(phi))
        normals.append(n)
        positions.append(tuple(RADIUS * c for c in n))
        uvs.append((s / SEGMENTS, r / RINGS))
indices = []
for r in range(RINGS):
    for s in range(SEGMENTS):
        a = r * (SEGMENTS + 1) + s
        b = a + SEGMENTS + 1
        indices += [a, b, a + 1, a + 1, b, b + 1]

data = b"".join(struct.pack("<3f", *p) for p in positions)
data += b"".join(struct.pack("<3f", *n) for n in normals)
data += b"".join(struct.pack("<2f", *t) for t in uvs)
data += struct.pack("<%dH" % len(indices), *indices)
data += b"\0" * (-len(data) % 4)
nv = len(positions)

materials, meshes, nodes = [], [], []


def sphere(name, x, y, material):
    materials.append(dict(name=name, **material))
    meshes.append({"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3,
                                   "material": len(materials) - 1}]})
    nodes.append({"name": name, "mesh": len(meshes) - 1, "translation": [x, y, 0]})


for row, roughness in enumerate((0.1, 0.4, 0.7, 1.0)):
    for col, metallic in enumerate((0.0, 1 / 3, 2 / 3, 1.0)):
        sphere("m%d_r%d" % (col, row), (col - 2) * 1.25, (1.5 - row) * 1.25,
               {"pbrMetallicRoughness": {"baseColorFactor": [1.0, 0.78, 0.34, 1.0], "metallicFactor": metallic,
                                         "roughnessFactor": roughness}})
sphere("emissive", 2 * 1.25, 0.0,
       {"pbrMetallicRoughness": {"baseColorFactor": [0.05, 0.05, 0.05, 1.0], "metallicFactor": 0.0,
                                 "roughnessFactor": 0.8},
        "emissiveFactor": [1.0, 0.35, 0.1], "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 2.0}}})

doc = {
    "asset": {"version": "2.0", "generator": "tests/data/gltf/spheres/make_spheres.py"},
    "extensionsUsed": ["KHR_materials_emissive_strength"],
    "scene": 0, "scenes": [{"nodes": list(range(len(nodes)))}], "nodes": nodes, "meshes": meshes,
    "materials": materials,
    "buffers": [{"byteLength": len(data),
                 "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": nv * 12},
                    {"buffer": 0, "byteOffset": nv * 12, "byteLength": nv * 12},
                    {"buffer": 0, "byteOffset": nv * 24, "byteLength": nv * 8},
                    {"buffer": 0, "byteOffset": nv * 32, "byteLength": len(indices) * 2}],
    "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": nv, "type": "VEC3",
         "min": [-RADIUS] * 3, "max": [RADIUS] * 3},
        {"bufferView": 1, "componentType": 5126, "count": nv, "type": "VEC3"},
        {"bufferView": 2, "componentType": 5126, "count": nv, "type": "VEC2"},
        {"bufferView": 3, "componentType": 5123, "count": len(indices), "type": "SCALAR"},
    ],
}
with open("spheres.gltf", "w") as f:
    json.dump(doc, f, indent=1)
    f.write("\n")

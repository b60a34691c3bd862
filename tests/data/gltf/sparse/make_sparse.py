#!/usr/bin/env python3
"""Writes sparse.gltf and sparse_unordered.gltf (run by hand; GltfModelTest reads them).

sparse.gltf: one quad (triangles 0 1 2, 0 2 3) whose accessors are sparse, one per index type:
- POSITION: dense (0,0,0) (1,0,0) (1,1,0) (0,1,0); UNSIGNED_SHORT indices 1, 3 replace vertices 1
  and 3 by (2,0,0) and (0,2,0).
- TEXCOORD_0: no bufferView (zeros); UNSIGNED_INT indices 0, 2 set (0.25,0.5) and (1,1).
- a POSITION morph target: no bufferView; an UNSIGNED_BYTE index 2 sets its delta to (0,0,1);
  the mesh's weight is 1, so vertex 2 rests at (1,1,1).
sparse_unordered.gltf: the same with POSITION's sparse indices 3, 1 (not strictly increasing).
"""
import base64
import json
import struct


def build(position_indices):
    b = b""
    b += struct.pack("<12f", 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0)  # 0: dense positions
    b += struct.pack("<6H", 0, 1, 2, 0, 2, 3)  # 48: triangle indices
    b += struct.pack("<2H", *position_indices)  # 60: sparse POSITION indices
    b += struct.pack("<6f", 2, 0, 0, 0, 2, 0)  # 64: sparse POSITION values
    b += struct.pack("<B3x", 2)  # 88: sparse target index (+3 bytes of padding)
    b += struct.pack("<3f", 0, 0, 1)  # 92: sparse target value
    b += struct.pack("<2I", 0, 2)  # 104: sparse TEXCOORD_0 indices
    b += struct.pack("<4f", 0.25, 0.5, 1, 1)  # 112: sparse TEXCOORD_0 values
    views = [(0, 48), (48, 12), (60, 4), (64, 24), (88, 1), (92, 12), (104, 8), (112, 16)]

    def sparse(count, index_view, component, value_view):
        return {"count": count, "indices": {"bufferView": index_view, "componentType": component},
                "values": {"bufferView": value_view}}

    return {
        "asset": {"version": "2.0", "generator": "tests/data/gltf/sparse/make_sparse.py"},
        "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 2}, "indices": 1,
                                    "targets": [{"POSITION": 3}]}], "weights": [1]}],
        "buffers": [{"byteLength": len(b),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(b).decode()}],
        "bufferViews": [{"buffer": 0, "byteOffset": o, "byteLength": n} for o, n in views],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
             "min": [0, 0, 0], "max": [2, 2, 0], "sparse": sparse(2, 2, 5123, 3)},
            {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"},
            {"componentType": 5126, "count": 4, "type": "VEC2", "sparse": sparse(2, 6, 5125, 7)},
            {"componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [0, 0, 1],
             "sparse": sparse(1, 4, 5121, 5)},
        ],
    }


for name, indices in (("sparse.gltf", (1, 3)), ("sparse_unordered.gltf", (3, 1))):
    with open(name, "w") as f:
        json.dump(build(indices), f, indent=1)
        f.write("\n")

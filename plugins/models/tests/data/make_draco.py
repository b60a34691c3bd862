# Writes BoxTextured_draco.gltf, a KHR_draco_mesh_compression copy of scenes/models/BoxTextured
# made by Debian's draco_transcoder (package `draco`), positions and uvs quantized to 14 bits
# over their ranges (the box's 1 unit, the uvs' 6), normals to 10, as one self-contained file (run from this folder:
# python3 make_draco.py ../../../../scenes/models/BoxTextured/BoxTextured.gltf).
# draco_transcoder does not read data-URI images and writes external files, so the texture goes
# out to a PNG first and the Draco buffer and the PNG come back in as data URIs.
# ModelsGLTest.DracoCopyDrawsLikeTheOriginal compares the two renders.
import base64, json, os, subprocess, sys, tempfile

src = json.load(open(sys.argv[1]))
with tempfile.TemporaryDirectory() as tmp:
    doc = json.loads(json.dumps(src))
    for k, image in enumerate(doc["images"]):
        uri = image["uri"]
        with open(os.path.join(tmp, "image%d.png" % k), "wb") as f:
            f.write(base64.b64decode(uri[uri.index(",") + 1:]))
        image["uri"] = "image%d.png" % k
    json.dump(doc, open(os.path.join(tmp, "in.gltf"), "w"))
    subprocess.run(["draco_transcoder", "-qp", "14", "-qt", "14", "-qn", "10", "-i", os.path.join(tmp, "in.gltf"), "-o", os.path.join(tmp, "out.gltf")], check=True)
    out = json.load(open(os.path.join(tmp, "out.gltf")))
    for item in out["buffers"] + out.get("images", []):
        mime = "image/png" if item.get("uri", "").endswith(".png") else "application/octet-stream"
        data = open(os.path.join(tmp, item["uri"]), "rb").read()
        item["uri"] = "data:%s;base64,%s" % (mime, base64.b64encode(data).decode())
out["asset"]["generator"] = "plugins/models/tests/data/make_draco.py (draco_transcoder)"
with open("BoxTextured_draco.gltf", "w") as f:
    json.dump(out, f, indent=1)
    f.write("\n")

// Compressed glTF geometry, decoded into plain buffers before the loader's checks see the
// model: KHR_draco_mesh_compression (Debian's libdraco) and EXT_meshopt_compression (Debian's
// libmeshoptimizer). Each decoded accessor or view points at a new, tightly packed buffer, so
// the rest of the loader reads it like any other. Private to the models plugin's loading path.
#pragma once

#include "gltf_model.hpp"

namespace tinygltf {
class Model;
}

namespace models {

// tinygltf 2.7.0 refuses what compressed files legitimately hold (an indices accessor without a
// bufferView); when `bytes` (a .gltf, or a .glb when `glb`) uses a compression extension, writes
// the file tinygltf accepts to `out` and returns true: a Draco primitive's indices accessor
// points at the Draco payload's view until decode_draco replaces it; a meshopt fallback buffer
// without data (no uri) holds one byte until decode_meshopt gives its views their decoded
// buffers, its index added to `fallbacks`. Files without one are not re-parsed, nor are files
// whose JSON does not parse (tinygltf refuses them with its message).
bool prepare_compressed(const std::vector<unsigned char> &bytes, bool glb, std::vector<unsigned char> &out,
                        std::vector<int> &fallbacks);

// Decodes every primitive's KHR_draco_mesh_compression payload (the accessors' counts count
// toward limits.max_vertices before anything is decoded); throws ModelError naming the file,
// the primitive and the defect.
void decode_draco(const std::string &name, tinygltf::Model &g, const Limits &limits);

// Decodes every bufferView's EXT_meshopt_compression data (with its filter) into a buffer of
// its own, the decoded bytes summed over the file refused over limits.max_file_bytes before
// any is decoded; a view left in a fallback buffer is refused. Throws ModelError naming the
// file, the bufferView and the defect.
void decode_meshopt(const std::string &name, tinygltf::Model &g, const Limits &limits,
                    const std::vector<int> &fallbacks);

} // namespace models

// Frame graph compilation: ordering, culling and resource lifetimes, independent of GL.
#pragma once

#include "atoll/plugin.h"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace atl::graph {

// Cycles, missing producers, two writers of one resource, unknown names.
class GraphError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct ResourceInfo {
    std::string name;
    atoll_format format = ATOLL_FORMAT_RGBA16F;
    uint32_t width = 0, height = 0; // 0: output size times scale
    float scale = 1.0f;
    bool persistent = false;
    uint32_t layers = 0; // 0: a 2D texture; >= 1: a 2D array texture of that many layers
    bool cube = false;   // a cube map with a full mip chain (ATOLL_RESOURCE_CUBE); layers 0
};

struct PassInfo {
    std::string name;
    std::string owner; // plugin id, for messages
    std::vector<std::string> reads;
    std::vector<std::string> writes; // a name also in reads is a modification
    bool side_effect = false;
    int32_t order = 0; // among modifiers of one resource: lower first; ties by registration
    // Read when some pass writes them, ignored otherwise: a geometry pass uses the lights or
    // shadow maps of a lighting plugin only when one is loaded.
    std::vector<std::string> optional_reads;
};

struct CompiledPass {
    size_t pass = 0;                    // index into the PassInfo list
    std::vector<std::string> first_use; // transient resources to acquire before it runs
    std::vector<std::string> last_use;  // transient resources to release after it runs
};

struct CompiledGraph {
    std::vector<CompiledPass> order; // live passes in execution order
    std::vector<size_t> culled;      // indices of passes that will not run
    std::vector<std::string> live_resources;
};

// Resource versions: a pass that reads and writes R modifies it; the modifiers of R run after
// R's one pure writer, sorted by `order` where the data leaves them free; read-only users of R
// see its last version, so they follow every writer of R whatever its order.
// A pass is live when it has a side effect or writes something a live pass reads or `outputs`
// names (Filament-style reference-count culling). Throws GraphError naming the passes and
// resources involved.
CompiledGraph compile(const std::vector<PassInfo> &passes, const std::vector<ResourceInfo> &resources,
                      const std::vector<std::string> &outputs);

// Key of a poolable texture.
struct TextureKey {
    atoll_format format;
    uint32_t width, height;
    uint32_t layers = 0; // as ResourceInfo::layers
    bool cube = false;   // as ResourceInfo::cube
    bool operator==(const TextureKey &) const = default;
};

// The texture `r` needs in a frame of width x height (its own size, or the frame's times scale).
TextureKey texture_key(const ResourceInfo &r, uint32_t width, uint32_t height);

class TextureAllocator {
public:
    virtual ~TextureAllocator() = default;
    virtual uint32_t create(const TextureKey &key) = 0;
    virtual void destroy(uint32_t texture) = 0;
};

// Transient textures: released ones are reused by later acquires of the same key.
class TexturePool {
public:
    explicit TexturePool(TextureAllocator &allocator) : allocator_(allocator) {}
    ~TexturePool();
    TexturePool(const TexturePool &) = delete;
    TexturePool &operator=(const TexturePool &) = delete;

    uint32_t acquire(const TextureKey &key);
    void release(uint32_t texture);
    void clear(); // destroys every free texture
    size_t allocated() const { return entries_.size(); }
    uint64_t allocated_bytes() const; // of every texture the pool owns, in use or free

private:
    struct Entry {
        TextureKey key;
        uint32_t texture;
        bool in_use;
    };
    TextureAllocator &allocator_;
    std::vector<Entry> entries_;
};

uint64_t bytes_per_texel(atoll_format format);

} // namespace atl::graph

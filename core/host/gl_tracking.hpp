// GL objects a plugin creates are recorded against it, so unloading the plugin releases every
// one it did not delete itself. The plugin's glad resolves entry points through
// tracking_proc_address, which hands out recording wrappers for the create/delete functions.
#pragma once

#include "gl/gl_context.hpp"

#include <cstdint>
#include <set>
#include <string>

namespace atl::host {

enum class GlObject {
    buffer,
    texture,
    vertex_array,
    framebuffer,
    renderbuffer,
    sampler,
    query,
    program_pipeline,
    transform_feedback,
    program,
    shader,
    count
};

class GlLedger {
public:
    void add(GlObject type, uint32_t name) {
        if (name) objects_[static_cast<int>(type)].insert(name);
    }
    void remove(GlObject type, uint32_t name) { objects_[static_cast<int>(type)].erase(name); }
    size_t size() const;
    // Deletes every recorded object; returns how many there were.
    size_t release_all();

private:
    std::set<uint32_t> objects_[static_cast<int>(GlObject::count)];
};

// The ledger wrappers record into while the host runs plugin code (null: no recording).
// The host sets it around every call into a plugin.
GlLedger *current_ledger();
class LedgerScope {
public:
    explicit LedgerScope(GlLedger *ledger);
    ~LedgerScope();
    LedgerScope(const LedgerScope &) = delete;
    LedgerScope &operator=(const LedgerScope &) = delete;

private:
    GlLedger *previous_;
};

gl::ProcAddress tracking_proc_address(const char *name);

} // namespace atl::host

#include "util/heap.hpp"

#include <cstdlib>
#include <cstring>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace atl::heap {

bool keep_freed_memory() {
#if defined(__GLIBC__)
    if (const char *own = std::getenv("ATOLL_HEAP"); own && std::strcmp(own, "system") == 0) return false;
    if (const char *tunables = std::getenv("GLIBC_TUNABLES"); tunables && std::strstr(tunables, "glibc.malloc."))
        return false;
    // Both: setting either turns off glibc's own threshold adjustment, so without the first the
    // blocks above the default 128 KiB would each be a mapping of their own, unmapped on free.
    // 32 MiB is the largest mmap threshold glibc accepts on 64-bit targets.
    // benchmarks/ogre-side-by-side.sh (PEER_HEAP=atoll) gives the OGRE peer these two values as
    // glibc tunables: change them together.
    const bool mapped = mallopt(M_MMAP_THRESHOLD, 32 << 20) == 1;
    const bool trimmed = mallopt(M_TRIM_THRESHOLD, 1 << 30) == 1;
    return mapped && trimmed;
#else
    return false;
#endif
}

} // namespace atl::heap

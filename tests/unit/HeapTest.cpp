// core/util/heap.hpp: the heap settings the programs make for llvmpipe's per-draw allocations.
// Each test runs in a process of its own (gtest_discover_tests), so the process-wide settings
// of one do not reach another.
#include "util/heap.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#if defined(__SANITIZE_ADDRESS__)
#define ATOLL_OWN_MALLOC 1 // AddressSanitizer's allocator replaces glibc's and ignores mallopt
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ATOLL_OWN_MALLOC 1
#endif
#endif

TEST(HeapTest, TheUsersOwnSettingsWin) {
    setenv("ATOLL_HEAP", "system", 1);
    EXPECT_FALSE(atl::heap::keep_freed_memory()) << "ATOLL_HEAP=system leaves glibc's defaults";
    unsetenv("ATOLL_HEAP");
    setenv("GLIBC_TUNABLES", "glibc.malloc.trim_threshold=131072", 1);
    EXPECT_FALSE(atl::heap::keep_freed_memory()) << "a glibc.malloc tunable is the user's choice";
    unsetenv("GLIBC_TUNABLES");
}

// A block of 24 MiB comes from the heap instead of a mapping of its own (glibc's default for
// anything over 128 KiB), and once freed it stays in the process for the next one.
TEST(HeapTest, FreedMemoryStaysInTheProcess) {
#if !defined(__GLIBC__) || defined(ATOLL_OWN_MALLOC)
    GTEST_SKIP() << "glibc's allocator only";
#else
    unsetenv("ATOLL_HEAP");
    unsetenv("GLIBC_TUNABLES");
    ASSERT_TRUE(atl::heap::keep_freed_memory());
    const size_t n = size_t(24) << 20;
    const size_t mapped_before = mallinfo2().hblkhd;
    auto *p = static_cast<char *>(std::malloc(n));
    ASSERT_NE(p, nullptr);
    std::memset(p, 1, n);
    EXPECT_EQ(mallinfo2().hblkhd, mapped_before) << "the block was mapped on its own, to be unmapped on free";
    std::free(p);
    EXPECT_GE(mallinfo2().keepcost, n) << "the freed block went back to the kernel";
#endif
}

// The process's heap, set up for a renderer on a software GL driver.
#pragma once

namespace atl::heap {

// Keeps memory that is freed on the C heap in the process, for the next frame to reuse, instead
// of glibc handing it back to the kernel as soon as the top of the heap is free. llvmpipe
// allocates and frees its vertex and bin storage for every draw; with glibc's defaults that
// memory went back to the kernel and was faulted in again, page by page, on every draw: on the
// island, water.draw spent 39 of its 80 ms a frame on the CPU, much of it in page faults, and
// 12 of 52 with this (benchmarks/README.md). The cost is a heap that stays at its peak.
//
// Call it first in main(), before any thread starts: mallopt is process-wide. Does nothing off
// glibc, when ATOLL_HEAP=system, or when GLIBC_TUNABLES sets any glibc.malloc tunable (the
// user's choice wins). Returns whether it changed anything.
bool keep_freed_memory();

} // namespace atl::heap

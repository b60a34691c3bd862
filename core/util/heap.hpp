// The process's heap, set up for a renderer on a software GL driver.
#pragma once

namespace atl::heap {

// Keeps memory that is freed on the C heap in the process, for the next frame to reuse, instead
// of glibc handing it back to the kernel as soon as the top of the heap is free. llvmpipe
// allocates and frees its vertex and bin storage for every draw; with glibc's defaults that
// memory goes back to the kernel and is faulted in again, page by page, on the next draw, which
// shows as CPU time in the draw passes (benchmarks/README.md, "The heap", compares the two). The
// cost is a heap that stays at its peak.
//
// Call it first in main(), before any thread starts: mallopt is process-wide. Does nothing off
// glibc, when ATOLL_HEAP=system, or when GLIBC_TUNABLES sets any glibc.malloc tunable (the
// user's choice wins). Returns whether it changed anything.
bool keep_freed_memory();

} // namespace atl::heap

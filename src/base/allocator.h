// The process's heap policy for programs that build and drop the same large model many times
// (a study runs hundreds of points, a calibration hundreds of simulations).
#pragma once

namespace wt {

// Fixes glibc's mmap threshold (32 MiB) and trim threshold (64 MiB), so that the blocks one
// simulation frees (a few MiB of matrices) are reused by the next, not given back to the
// kernel and faulted in again page by page. Measured on a 200-point study of short runs on two
// MPI ranks: the worker rank (computing on its main thread) trimmed 2 MiB off its heap and
// grew it back at every point, 45 000 page faults against 2 900 with this, and 9% more CPU
// (docs/scaling.md, "Throughput"). The cost: the heap keeps its high-water mark until exit.
// No-op off glibc. Call first in main(), before any thread starts.
void KeepFreedMemoryForReuse();

}  // namespace wt

// Allocator settings for batch runs. A decomposition allocates and frees
// many mesh-sized arrays (cut levels, search buffers, dual graphs); with
// glibc's defaults each freed block above a dynamic threshold goes back to
// the OS and the next one is faulted in page by page again, which cost up
// to ~30% of the initial decomposition at 100K vertices. Keeping freed
// memory for reuse removes that. Process-wide, so only programs call it
// (the `tailor` CLI and the benchmarks), never the library itself.
#pragma once

namespace tailor {

/// Keeps blocks up to 32 MB on the heap and up to 512 MB of freed memory
/// mapped for reuse. No effect where the C library is not glibc, or when the
/// environment variable TAILOR_DEFAULT_MALLOC is set.
void tune_allocator_for_batch_runs();

}  // namespace tailor

// glibc malloc settings for batch runs (see allocator_tuning.h).
#include "framework/core/allocator_tuning.h"

#include <cstdlib>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace tailor {

void tune_allocator_for_batch_runs() {
#if defined(__GLIBC__)
  if (std::getenv("TAILOR_DEFAULT_MALLOC")) return;  // for comparisons and memory profiling
  // Setting either disables glibc's dynamic threshold, so set both.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's maximum on 64-bit
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
#endif
}

}  // namespace tailor

// The benchmarks run with the allocator settings of the `tailor` CLI (see
// framework/core/allocator_tuning.h), so their numbers are what users get.
#include "framework/core/allocator_tuning.h"

namespace {
const bool kTuned = (tailor::tune_allocator_for_batch_runs(), true);
}  // namespace

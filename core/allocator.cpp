#include "core/allocator.h"

#include <malloc.h>
#include <spdlog/spdlog.h>

#include <mutex>

namespace sixpack::core {

void tune_allocator() {
  static std::once_flag once;
  std::call_once(once, [] {
    // 32 MiB is the largest mmap threshold glibc accepts on 64-bit; larger values are refused.
    const bool ok =
        mallopt(M_MMAP_THRESHOLD, 32 << 20) == 1 && mallopt(M_TRIM_THRESHOLD, 1 << 30) == 1;
    if (!ok) spdlog::warn("mallopt refused the trim/mmap thresholds");
  });
}

}  // namespace sixpack::core

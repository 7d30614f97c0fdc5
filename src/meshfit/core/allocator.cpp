#include "meshfit/core/allocator.h"

#include <cstdlib>  // defines __GLIBC__ with glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace meshfit {

bool keep_freed_memory() {
#if defined(__GLIBC__)
  // 32 MiB is glibc's largest mmap threshold on 64-bit systems (a larger value is refused).
  constexpr int mmap_threshold = 32 << 20;
  constexpr int trim_threshold = 512 << 20;
  const bool mmap_ok = mallopt(M_MMAP_THRESHOLD, mmap_threshold) == 1;
  const bool trim_ok = mallopt(M_TRIM_THRESHOLD, trim_threshold) == 1;
  return mmap_ok && trim_ok;
#else
  return false;
#endif
}

}  // namespace meshfit

// Replacement of the global operator new and delete for the programs built on meshfit (the CLI with
// the editor's server, the benchmarks): allocations of 4 MiB or more are advised to the kernel as
// transparent huge pages (madvise MADV_HUGEPAGE on the block's whole 2 MiB pages), so that a large
// mesh's arrays are faulted in 2 MiB at a time instead of 4 KiB. This project's VMs take about 10 us
// for every page fault and have transparent huge pages in "madvise" mode: on a 4.8M-face scan
// `meshfit fit` took 893k faults and 34-41 s without it, 88k faults and 26-28 s with it
// (docs/performance.md; glibc's own GLIBC_TUNABLES=glibc.malloc.hugetlb=1, which a program cannot
// set for itself, gave 40k faults and 32 s). A library never replaces the allocator on its own:
// this file is an object library (meshfit_huge_pages) linked into executables only.
//
// The memory still comes from malloc and goes back with free, so memory from either side may be
// released by the other (C code, Eigen's malloc'd matrices and operator new's blocks all meet in
// one heap). Only the sizes at or above the threshold pay one madvise call. Left out under
// AddressSanitizer, which replaces the allocator itself and checks new/delete pairs.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#if defined(__linux__) && defined(MADV_HUGEPAGE) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)

namespace {

constexpr std::size_t huge_page = std::size_t{2} << 20;
constexpr std::size_t huge_threshold = std::size_t{4} << 20;  // holds at least one whole huge page

//! Advises the whole huge pages inside [p, p + size): a hint, whose refusal changes nothing (the
//! pages are then faulted 4 KiB at a time, as without it).
void advise_huge_pages(void* p, std::size_t size) noexcept {
  const auto at = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t begin = (at + huge_page - 1) & ~(huge_page - 1);
  const std::uintptr_t end = (at + size) & ~(huge_page - 1);
  if (begin < end) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

//! operator new's contract: a block of at least one byte, else the new-handler until it gives up.
void* allocate(std::size_t size) {
  for (;;) {
    if (void* p = std::malloc(size == 0 ? 1 : size)) {
      if (size >= huge_threshold) advise_huge_pages(p, size);
      return p;
    }
    const std::new_handler handler = std::get_new_handler();
    if (!handler) throw std::bad_alloc();
    handler();
  }
}

}  // namespace

// libstdc++'s nothrow forms call these (and catch); its aligned forms keep their own aligned_alloc
// and free, which pair with each other.
void* operator new(std::size_t size) { return allocate(size); }
void* operator new[](std::size_t size) { return allocate(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

#endif

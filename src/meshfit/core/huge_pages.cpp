// Replacement of the global operator new and delete for the programs built on meshfit (the CLI with
// the editor's server, the benchmarks): memory as transparent huge pages where the kernel allows
// them ("madvise" mode, as on this project's VMs), so that it is faulted in 2 MiB at a time
// instead of 4 KiB. These VMs take about 10 us for every 4 KiB page fault:
// - blocks of 4 MiB or more are advised (madvise MADV_HUGEPAGE on the block's whole 2 MiB pages):
//   on a 4.8M-face scan `meshfit fit` took 893k faults and 34-41 s without it, 88k faults and
//   26-28 s with it;
// - so is the heap that glibc grows with brk (its main arena, where blocks below the mmap threshold
//   live): it grows 64 MiB at a time (M_TOP_PAD, address space only, resident as touched), and each
//   growth is advised as soon as an allocation sees it. On issue 6's CLI run 5.4k -> 1.9k faults in
//   the whole process, its map 20.5 -> 13.4 ms, the fit 28.9 -> 21.7 ms, the run 194 -> 153 ms
//   and the peak memory 51.7 -> 52.6 MB (medians of 16, docs/performance.md). This
//   is what glibc's GLIBC_TUNABLES=glibc.malloc.hugetlb=1 does, which a program cannot set for
//   itself (it is read at start-up).
// A library never replaces the allocator on its own: this file is an object library
// (meshfit_huge_pages) linked into executables only. It also tracks the heap's high-water mark
// (the highest end of a heap block from operator new), which populate_heap_ahead (huge_pages.h)
// keeps faulted in ahead of from a thread of the program's choosing.
//
// The memory still comes from malloc and goes back with free, so memory from either side may be
// released by the other (C code, Eigen's malloc'd matrices and operator new's blocks all meet in
// one heap). Left out under AddressSanitizer, which replaces the allocator itself and checks
// new/delete pairs.

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iterator>
#include <limits>
#include <mutex>
#include <new>
#include <sstream>
#include <stop_token>
#include <string>
#include <thread>

#include "meshfit/core/huge_pages.h"

#if defined(__linux__)
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>
#endif
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#if defined(__linux__) && defined(MADV_HUGEPAGE) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)

namespace {

constexpr std::uintptr_t page = 4096;
constexpr std::size_t huge_page = std::size_t{2} << 20;
constexpr std::size_t huge_threshold = std::size_t{4} << 20;  // holds at least one whole huge page

//! x rounded down and up to a multiple of `unit` (a power of two).
constexpr std::uintptr_t round_down(std::uintptr_t x, std::uintptr_t unit) { return x & ~(unit - 1); }
constexpr std::uintptr_t round_up(std::uintptr_t x, std::uintptr_t unit) { return round_down(x + unit - 1, unit); }

//! Advises the whole huge pages inside [p, p + size): a hint, whose refusal changes nothing (the
//! pages are then faulted 4 KiB at a time, as without it).
void advise_huge_pages(void* p, std::size_t size) noexcept {
  const auto at = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t begin = round_up(at, huge_page);
  const std::uintptr_t end = round_down(at + size, huge_page);
  if (begin < end) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

#if defined(__GLIBC__)
constexpr int heap_step = 64 << 20;
std::atomic<std::uintptr_t> heap_advised{0};  //!< the heap's end when last seen (0: not yet)

//! Advises the heap's growth since it was last seen. sbrk(0) reads glibc's cached program break (no
//! system call; a pointer that glibc moves under its arena lock, read here without it, which at
//! worst sees the older value and leaves the growth to the next allocation). A growth is advised by
//! the one allocation whose exchange takes it over; a heap that was trimmed is only remembered at
//! its new end. The first call makes the heap grow heap_step at a time (address space, resident as
//! touched), so that each growth holds whole 2 MiB pages. Setting M_TOP_PAD also fixes glibc's mmap
//! threshold at its value then (no dynamic raise): the programs set it with keep_freed_memory().
std::uintptr_t advise_heap_growth() noexcept {
  static const bool stepped = mallopt(M_TOP_PAD, heap_step) == 1;
  static_cast<void>(stepped);
  void* const brk = sbrk(0);
  if (brk == reinterpret_cast<void*>(-1)) return 0;
  const auto end = reinterpret_cast<std::uintptr_t>(brk);
  std::uintptr_t seen = heap_advised.load(std::memory_order_relaxed);
  while (seen != end)
    if (heap_advised.compare_exchange_weak(seen, end, std::memory_order_relaxed)) {
      const std::uintptr_t begin = round_up(seen, page);
      if (seen != 0 && begin < end) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
      break;
    }
  return end;
}

std::atomic<std::uintptr_t> heap_high{0};  //!< the highest end of a heap block from operator new

//! Raises heap_high to the end of block [p, p + size) if the block is the heap's: below the program
//! break `brk` (blocks of their own mapping and thread arenas' blocks lie in the mapping area above
//! it; populate_heap_ahead checks the heap's start as well).
void note_heap_block(const void* p, std::size_t size, std::uintptr_t brk) noexcept {
  const auto at = reinterpret_cast<std::uintptr_t>(p);
  if (at >= brk) return;
  const std::uintptr_t end = at + size;
  std::uintptr_t high = heap_high.load(std::memory_order_relaxed);
  while (end > high && !heap_high.compare_exchange_weak(high, end, std::memory_order_relaxed)) {
  }
}
#else
std::uintptr_t advise_heap_growth() noexcept { return 0; }
void note_heap_block(const void*, std::size_t, std::uintptr_t) noexcept {}
#endif

//! operator new's contract: a block of at least one byte, else the new-handler until it gives up.
void* allocate(std::size_t size) {
  for (;;) {
    if (void* p = std::malloc(size == 0 ? 1 : size)) {
      note_heap_block(p, size, advise_heap_growth());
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

namespace meshfit {

#if defined(__linux__) && defined(__GLIBC__) && defined(MADV_HUGEPAGE) && defined(MADV_POPULATE_WRITE) && \
    !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
std::jthread populate_heap_ahead(std::size_t ahead) noexcept {
  try {
    return std::jthread([ahead](std::stop_token stop) {
      // Idle priority: the populates take a core only when no other thread wants it (a failure
      // leaves the thread at normal priority). They may still slow the faults of the work beside
      // them, which the host handles too: the read of issue 6's grid took 9.3 -> 12.6 ms.
      const sched_param idle{};
      pthread_setschedparam(pthread_self(), SCHED_IDLE, &idle);
      // The heap's start (/proc/self/stat's start_brk, field 47, after the parenthesized name):
      // a mark below it is not the heap's, and nothing is populated then.
      std::uintptr_t heap_start = std::numeric_limits<std::uintptr_t>::max();
      try {
        std::ifstream stat("/proc/self/stat");
        const std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
        if (const std::size_t name_end = text.rfind(')'); name_end != std::string::npos) {
          std::istringstream fields(text.substr(name_end + 1));
          std::string field;
          for (int k = 3; k <= 47 && fields >> field; ++k)
            if (k == 47) heap_start = std::strtoull(field.c_str(), nullptr, 10);
        }
      } catch (const std::exception&) {  // std::bad_alloc: left unknown, nothing populated
      }
      std::mutex m;
      std::condition_variable_any tick;
      std::unique_lock lock(m);
      std::uintptr_t done = 0;  // populated up to here
      while (!stop.stop_requested()) {
        const std::uintptr_t high = heap_high.load(std::memory_order_relaxed);
        void* const brk = sbrk(0);
        if (high >= heap_start && brk != reinterpret_cast<void*>(-1)) {
          // From the mark (below it the pages are resident already, or free holes left alone) to
          // `ahead` beyond it, within the heap's mapped part (below the program break), one huge
          // page at a time, so that a stop waits for one at most. The populate writes nothing: the
          // allocator's concurrent use of these pages is unaffected.
          const std::uintptr_t to = round_down(std::min(reinterpret_cast<std::uintptr_t>(brk), high + ahead), huge_page);
          std::uintptr_t from = std::max(done, round_up(high, page));
          while (from < to && !stop.stop_requested()) {
            const std::uintptr_t next = std::min(to, round_down(from + huge_page, huge_page));
            if (madvise(reinterpret_cast<void*>(from), next - from, MADV_POPULATE_WRITE) != 0) {
              if (errno == EINTR) continue;
              return;  // not supported, or the heap shrank: give up
            }
            from = next;
          }
          done = from;  // from >= done from the start
        }
        tick.wait_for(lock, stop, std::chrono::milliseconds(1), [] { return false; });
      }
    });
  } catch (...) {  // std::system_error: no thread
    return {};
  }
}

std::uintptr_t heap_mark() noexcept { return heap_high.load(std::memory_order_relaxed); }
#else
std::jthread populate_heap_ahead(std::size_t) noexcept { return {}; }
std::uintptr_t heap_mark() noexcept { return 0; }
#endif

}  // namespace meshfit

#pragma once
//! \file
//! The programs' side of huge_pages.cpp (the object library meshfit_huge_pages, linked into
//! executables only): what they may call besides the replaced operator new.

#include <cstddef>
#include <cstdint>
#include <thread>

namespace meshfit {

//! Starts a thread that keeps the `ahead` bytes of the heap above its high-water mark faulted in
//! (MADV_POPULATE_WRITE; whole transparent huge pages where the heap is advised), following the
//! mark as operator new's blocks raise it, so that the program's own threads find their new memory
//! resident instead of faulting it in. On this project's VMs (PVM; the kernel hands free 8 MiB
//! blocks back to the host) a fresh huge page costs 0.1-0.3 ms when the host still backs it and
//! about 3.5 ms when it must back it first, and a fresh `meshfit fit` of issue 6's grid met one or
//! two of those inside its fit stage alone (docs/performance.md). The thread runs at idle
//! priority (SCHED_IDLE), so it takes a core only when no other thread wants it (its faults may
//! still slow those of the threads beside it); it looks at the mark every millisecond. The
//! resident memory grows by up to `ahead` beyond what the process touches anyway. Stopping the
//! thread (the jthread's destructor) ends it after the populate in progress (at most 2 MiB). Returns an empty jthread where the replacement of operator new is left
//! out (AddressSanitizer, systems other than Linux with glibc) or no thread can be started: nothing
//! changes then.
std::jthread populate_heap_ahead(std::size_t ahead = std::size_t{8} << 20) noexcept;

//! The heap's high-water mark that populate_heap_ahead follows: the highest end of a block operator
//! new took from glibc's main heap so far; 0 where it is not tracked (as populate_heap_ahead).
std::uintptr_t heap_mark() noexcept;

}  // namespace meshfit

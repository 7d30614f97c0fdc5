#pragma once
//! \file
//! Process-wide allocator settings for programs built on meshfit (the CLI, the editor's server, the
//! benchmarks); a library never sets them on its own.

namespace meshfit {

//! Makes glibc's malloc keep freed memory for the next allocation instead of returning it to the
//! system: blocks up to 32 MiB come from the heap rather than from their own mappings, and the heap
//! is trimmed only when 512 MiB at its top are free. On this project's VMs every freshly mapped
//! 4 KiB page costs a fault of about 10 us, and glibc's defaults unmap the buffers of a large
//! patch's map, matrix and multigrid levels after each fit, so a second fit in the same process
//! (the editor's refits, the benchmarks' loops) paid those faults again: on issue 6's one-patch
//! fit 87k faults in 2 s of benchmark loop, 4.5k with these settings, and the fit 43 -> 28 ms
//! (docs/performance.md). The peak memory of one run is unchanged (what is kept was in use
//! before); a long-running process keeps up to its peak. Returns false when the C library is not
//! glibc or refused a setting (nothing else changes then).
bool keep_freed_memory();

// The programs also replace operator new (huge_pages.cpp, the object library meshfit_huge_pages
// linked into each executable): blocks of 4 MiB or more, and the heap as it grows, are advised as
// transparent huge pages.

}  // namespace meshfit

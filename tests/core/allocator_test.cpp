#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <thread>
#include <vector>

#include "meshfit/core/allocator.h"

#if defined(__GLIBC__)
#include <malloc.h>
#include <unistd.h>
#endif

namespace {

#if defined(__GLIBC__)
TEST(Allocator, glibc_keeps_a_freed_large_block_in_the_heap) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer replaces glibc's malloc, whose settings this test checks";
#endif
  ASSERT_TRUE(meshfit::keep_freed_memory());
  // A 4 MiB block, glibc's default would map on its own and unmap when freed, comes from the heap
  // now, and the heap keeps it once freed.
  const struct mallinfo2 before = mallinfo2();
  {
    std::vector<char> block(std::size_t{4} << 20, 1);
    EXPECT_EQ(mallinfo2().hblkhd, before.hblkhd) << "the block was mapped on its own";
  }
  EXPECT_GE(mallinfo2().fordblks, before.fordblks + (std::size_t{4} << 20) - 4096) << "the freed block was returned to the system";
}

TEST(Allocator, another_thread_allocates_from_the_same_heap) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer replaces glibc's malloc, whose settings this test checks";
#endif
  // This test's process starts no thread before (the setting holds for threads that have not yet
  // allocated). The main heap is the one the program break bounds; a thread's arena of its own is
  // a mapping of its own, above the break (where mmap places mappings).
  ASSERT_TRUE(meshfit::keep_freed_memory());
  std::uintptr_t at = 0, brk = 0;
  std::thread([&] {
    const std::vector<char> block(std::size_t{1} << 20, 1);
    at = reinterpret_cast<std::uintptr_t>(block.data());
    brk = reinterpret_cast<std::uintptr_t>(sbrk(0));
  }).join();
  EXPECT_LT(at, brk) << "the thread's block is not in the main heap";
}
#else
TEST(Allocator, is_left_alone_outside_glibc) { EXPECT_FALSE(meshfit::keep_freed_memory()); }
#endif

}  // namespace

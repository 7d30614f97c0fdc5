#include <gtest/gtest.h>

#include <cstdlib>
#include <vector>

#include "meshfit/core/allocator.h"

#if defined(__GLIBC__)
#include <malloc.h>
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
#else
TEST(Allocator, is_left_alone_outside_glibc) { EXPECT_FALSE(meshfit::keep_freed_memory()); }
#endif

}  // namespace

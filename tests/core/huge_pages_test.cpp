// The programs' operator new (src/meshfit/core/huge_pages.cpp, linked into this test as into the CLI
// and the benchmarks): large blocks and the heap's growth advised as transparent huge pages, a
// small block of its own mapping left alone; the heap above its mark made resident on the side.

#include <gtest/gtest.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <new>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "meshfit/core/huge_pages.h"

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace {

//! The VmFlags of the mapping of /proc/self/smaps that holds address `at`; empty when none does.
std::string mapping_flags(const void* at) {
  const auto address = reinterpret_cast<std::uintptr_t>(at);
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    // A mapping's first line: "begin-end perms offset dev inode [path]", in hexadecimal.
    const std::size_t dash = line.find('-');
    const std::size_t space = line.find(' ');
    if (dash != std::string::npos && space != std::string::npos && dash < space &&
        line.find_first_not_of("0123456789abcdef") == dash) {
      const std::uintptr_t begin = std::stoull(line.substr(0, dash), nullptr, 16);
      const std::uintptr_t end = std::stoull(line.substr(dash + 1, space - dash - 1), nullptr, 16);
      inside = begin <= address && address < end;
      continue;
    }
    if (inside && line.rfind("VmFlags:", 0) == 0) return line.substr(8) + " ";
  }
  return {};
}

bool has_flag(const std::string& flags, const std::string& flag) { return flags.find(" " + flag + " ") != std::string::npos; }

//! The mapping tests: skipped where huge_pages.cpp is left out or the kernel has no huge pages.
class HugePages : public ::testing::Test {
 protected:
  void SetUp() override {
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "AddressSanitizer keeps its own allocator (huge_pages.cpp is left out)";
#endif
    if (!std::filesystem::exists("/sys/kernel/mm/transparent_hugepage")) GTEST_SKIP() << "no transparent huge pages here";
  }
  //! The VmFlags of the mapping that holds the middle of a block of `bytes` from operator new.
  static std::string flags_of_a_block(std::size_t bytes) {
    std::vector<char> block(bytes);
    return mapping_flags(block.data() + block.size() / 2);
  }
};

TEST_F(HugePages, a_large_block_is_advised_as_huge_pages) {
  // 64 MiB: above glibc's mmap threshold whatever the process settings, so the block is a mapping
  // of its own, and its middle is inside whole 2 MiB pages.
  const std::string flags = flags_of_a_block(std::size_t{64} << 20);
  ASSERT_FALSE(flags.empty()) << "no mapping holds the block";
  EXPECT_TRUE(has_flag(flags, "hg")) << "VmFlags:" << flags;
}

TEST_F(HugePages, a_small_block_is_not_advised) {
  // 3 MiB: below the 4 MiB threshold, and above glibc's default mmap threshold (this test does not
  // raise it), so a mapping of its own, which nothing else advised.
  const std::string flags = flags_of_a_block(std::size_t{3} << 20);
  ASSERT_FALSE(flags.empty()) << "no mapping holds the block";
  EXPECT_FALSE(has_flag(flags, "hg")) << "VmFlags:" << flags;
}

#if defined(__GLIBC__)
TEST_F(HugePages, the_heap_grown_by_allocations_is_advised_as_huge_pages) {
  // 64 KiB blocks: below glibc's default mmap threshold, so taken from the heap, which they make
  // grow (the program break moves) within at most 64 MiB + 64 KiB of them. The block after the
  // growth lies in the grown part, which the growing allocation advised.
  const void* const before = sbrk(0);
  std::vector<std::vector<char>> blocks;
  while (sbrk(0) == before && blocks.size() < 2048) blocks.emplace_back(std::size_t{64} << 10);
  ASSERT_NE(sbrk(0), before) << "the heap did not grow";
  const std::vector<char> probe(std::size_t{64} << 10);
  const std::string flags = mapping_flags(probe.data() + probe.size() / 2);
  ASSERT_FALSE(flags.empty()) << "no mapping holds the block";
  EXPECT_TRUE(has_flag(flags, "hg")) << "VmFlags:" << flags;
}
#endif

#if defined(__GLIBC__)
//! How many of the 4 KiB pages of [begin, begin + bytes) are resident (begin page-aligned).
std::size_t resident_pages(std::uintptr_t begin, std::size_t bytes) {
  std::vector<unsigned char> in(bytes / 4096);
  if (mincore(reinterpret_cast<void*>(begin), bytes, in.data()) != 0) return 0;
  std::size_t n = 0;
  for (const unsigned char c : in) n += c & 1;
  return n;
}

TEST_F(HugePages, the_heap_above_its_mark_is_made_resident_on_the_side) {
  {
    // The kernel's MADV_POPULATE_WRITE (Linux 5.14), on a mapping of the test's own.
    void* const probe = mmap(nullptr, 4096, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    ASSERT_NE(probe, MAP_FAILED);
    const bool supported = madvise(probe, 4096, MADV_POPULATE_WRITE) == 0;
    munmap(probe, 4096);
    if (!supported) GTEST_SKIP() << "no MADV_POPULATE_WRITE in this kernel";
  }
  // A heap block (64 KiB: below glibc's default mmap threshold) sets the mark at least at its end;
  // the megabyte from one page above the mark was never touched (nothing was allocated there) and
  // lies below the program break (the heap grows 64 MiB ahead of its blocks, huge_pages.cpp).
  const std::vector<char> block(std::size_t{64} << 10, 1);
  const std::uintptr_t mark = meshfit::heap_mark();
  ASSERT_GE(mark, reinterpret_cast<std::uintptr_t>(block.data()) + block.size());
  const std::uintptr_t begin = ((mark + 4095) & ~std::uintptr_t{4095}) + 4096;
  constexpr std::size_t bytes = std::size_t{1} << 20;
  ASSERT_LE(begin + bytes, reinterpret_cast<std::uintptr_t>(sbrk(0))) << "the megabyte is not the heap's";
  if (resident_pages(begin, bytes) == bytes / 4096) GTEST_SKIP() << "the pages above the mark are resident already";
  std::size_t resident = 0;
  {
    const std::jthread ahead = meshfit::populate_heap_ahead(std::size_t{4} << 20);
    ASSERT_TRUE(ahead.joinable()) << "no thread";
    for (int wait = 0; wait < 1000 && (resident = resident_pages(begin, bytes)) < bytes / 4096; ++wait)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }  // stopped and joined here
  EXPECT_EQ(resident, bytes / 4096) << "of the megabyte above the heap's mark, after 10 s";
  EXPECT_EQ(block[block.size() / 2], 1) << "the block below the mark changed";
}
#endif

//! operator new's contract, which the replacement keeps. Not under AddressSanitizer, whose
//! allocator stops the process on an impossible size unless told to return null.
class HugePagesNew : public ::testing::Test {
 protected:
  void SetUp() override {
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "AddressSanitizer aborts on an impossible allocation size";
#endif
  }
};

TEST_F(HugePagesNew, an_impossible_size_throws_bad_alloc) {
  EXPECT_THROW(static_cast<void>(::operator new(std::numeric_limits<std::size_t>::max() / 2)), std::bad_alloc);
}

TEST_F(HugePagesNew, the_new_handler_is_called_until_it_gives_up) {
  static int calls = 0;
  calls = 0;
  const std::new_handler previous = std::set_new_handler([] {
    if (++calls == 3) std::set_new_handler(nullptr);
  });
  EXPECT_THROW(static_cast<void>(::operator new(std::numeric_limits<std::size_t>::max() / 2)), std::bad_alloc);
  std::set_new_handler(previous);
  EXPECT_EQ(calls, 3);
}

}  // namespace

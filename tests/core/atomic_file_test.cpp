#include "meshfit/core/atomic_file.h"

#include <gtest/gtest.h>

#include "meshfit/core/error.h"
#include "support/test_support.h"

namespace meshfit {
namespace fs = std::filesystem;

TEST(AtomicFile, writes_whole_file) {
  test::TempDir dir;
  write_file_atomically(dir / "a.txt", "hello\n");
  EXPECT_EQ(test::read_file(dir / "a.txt"), "hello\n");
}

TEST(AtomicFile, failed_write_leaves_old_file_and_no_temporary) {
  test::TempDir dir;
  write_file_atomically(dir / "a.txt", "old");
  EXPECT_THROW(write_file_atomically(dir / "a.txt",
                                     [](std::ostream& out) {
                                       out << "half";
                                       throw IoError("disk full");
                                     }),
               IoError);
  EXPECT_EQ(test::read_file(dir / "a.txt"), "old");
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path())) ++n;
  EXPECT_EQ(n, 1u);
}

TEST(AtomicFile, unwritable_folder_is_an_io_error) {
  test::TempDir dir;
  EXPECT_THROW(write_file_atomically(dir / "no" / "such" / "folder.txt", "x"), IoError);
}

}  // namespace meshfit

// The whole fit's solves (the parametrization's sparse LU, the least-squares Cholesky) on a corpus
// mesh give bitwise the same network whatever the thread count.

#include <gtest/gtest.h>

#include <string>

#include "support/test_support.h"

namespace meshfit {
namespace {

TEST(SolverThreads, a_corpus_fit_is_bitwise_the_same_on_one_and_two_threads) {
  test::TempDir dir;
  const std::string mesh = test::corpus_mesh("bunny00.off").string();
  for (const char* threads : {"1", "2"}) {
    const test::CliResult run =
        test::run_cli({"fit", mesh, "--threads", threads, "-o", (dir / (std::string("t") + threads + ".json")).string(), "-q"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
  }
  const std::string one = test::read_file(dir / "t1.json"), two = test::read_file(dir / "t2.json");
  EXPECT_FALSE(one.empty());
  EXPECT_EQ(one, two);
}

}  // namespace
}  // namespace meshfit

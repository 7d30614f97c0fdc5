// `meshfit fit` gives the same bytes whatever the thread count: on dev-corpus meshes, one thread
// against eight (more than the machine's cores, so work is split and stolen differently).

#include <gtest/gtest.h>

#include <string>

#include "support/test_support.h"

namespace meshfit {
namespace {

//! A STEP file from its DATA section on: the header holds the file's name and time of writing.
std::string step_data(const std::string& step) {
  const std::size_t data = step.find("\nDATA;");
  EXPECT_NE(data, std::string::npos);
  return data == std::string::npos ? step : step.substr(data);
}

class FitDeterminism : public ::testing::TestWithParam<std::string> {};

TEST_P(FitDeterminism, one_and_eight_threads_write_the_same_network_and_step_data) {
  test::TempDir dir;
  const std::string mesh = test::corpus_mesh(GetParam()).string();
  for (const char* threads : {"1", "8"}) {
    const test::CliResult r = test::run_cli({"fit", mesh, "--threads", threads, "-o", (dir / (std::string(threads) + ".step")).string(), "-o",
                                             (dir / (std::string(threads) + ".json")).string(), "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const std::string one = test::read_file(dir / "1.json"), eight = test::read_file(dir / "8.json");
  EXPECT_GT(one.size(), 1000u);
  EXPECT_TRUE(one == eight) << "the network JSON differs between 1 and 8 threads";
  EXPECT_TRUE(step_data(test::read_file(dir / "1.step")) == step_data(test::read_file(dir / "8.step")))
      << "the STEP DATA section differs between 1 and 8 threads";
}

INSTANTIATE_TEST_SUITE_P(DevCorpus, FitDeterminism, ::testing::Values("fandisk.off", "elephant.off", "bunny00.off"), test::CorpusTestName{});

}  // namespace
}  // namespace meshfit

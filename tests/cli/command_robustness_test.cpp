// Bad input through the whole commands, not only the readers: `meshfit fit` and `meshfit segment`
// on damaged files and files whose headers promise absurd sizes exit 0 with their outputs or 3
// with a message naming the file and no output at all; never a crash, an internal error or a
// partial file. And the internal-failure exit code 1, reached by running out of memory.

#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <string>
#include <sys/wait.h>
#include <utility>
#include <vector>

#include "meshfit/mesh/shapes.h"
#include "meshfit/mesh/write_mesh.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

namespace fs = std::filesystem;

//! Runs `meshfit fit FILE -o out.step` and `meshfit segment FILE -o out.json` and checks each
//! outcome: exit 0 and the output written, or exit 3, "meshfit: error: " and the file's name on
//! stderr, and no output file.
void expect_whole_or_refused(const fs::path& file, const test::TempDir& dir, const std::string& what) {
  const std::vector<std::pair<std::string, fs::path>> commands{{"fit", dir / "out.step"}, {"segment", dir / "out.json"}};
  for (const auto& [command, output] : commands) {
    fs::remove(output);
    const test::CliResult r = test::run_cli({command, file.string(), "-o", output.string(), "-q"});
    SCOPED_TRACE(command + " on " + what + ": " + r.err);
    if (r.exit_code == 0) {
      EXPECT_TRUE(fs::is_regular_file(output));
      continue;
    }
    EXPECT_EQ(r.exit_code, 3);
    EXPECT_NE(r.err.find("meshfit: error: "), std::string::npos);
    EXPECT_EQ(r.err.find("internal"), std::string::npos);
    EXPECT_FALSE(fs::exists(output));
    // The message names the file (read errors) or the mesh's own problem (segmentation).
    if (r.err.find("segment") == std::string::npos && r.err.find("tile") == std::string::npos &&
        r.err.find("layout") == std::string::npos && r.err.find("quad") == std::string::npos) {
      EXPECT_NE(r.err.find(file.filename().string()), std::string::npos);
    }
  }
}

TEST(CommandRobustness, damaged_files_of_every_format_are_fitted_whole_or_refused) {
  // Given a small closed mesh written in every format and damaged at random (bytes changed, the
  // file cut short, pieces repeated),
  test::TempDir dir;
  const PolygonSoup soup = shapes::icosphere(1);
  std::mt19937 random(2026);
  for (const auto& [name, format] : test::every_mesh_format()) {
    write_mesh(dir / name, soup, {.format = format});
    const std::string original = test::read_file(dir / name);
    for (int trial = 0; trial < 8; ++trial) {
      const std::string data = test::damaged(original, random, 3);
      // when fitted or segmented, then the command writes its output or refuses with exit 3.
      const fs::path file = dir / ("damaged-" + std::to_string(trial) + "-" + name);
      test::write_file(file, data);
      expect_whole_or_refused(file, dir, name + " trial " + std::to_string(trial));
    }
  }
}

TEST(CommandRobustness, headers_that_promise_absurd_sizes_are_refused) {
  test::TempDir dir;
  std::string stl(80, ' ');
  stl += std::string("\xff\xff\xff\x7f", 4);  // 2^31 - 1 triangles, none there
  stl += std::string(50, '\0');
  const std::vector<std::pair<std::string, std::string>> files{
      {"counts.off", "OFF\n999999999999 999999999999 0\n0 0 0\n"},
      {"faces.off", "OFF\n3 2000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"},
      {"polygon.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n"},
      {"vertices.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\n"
                       "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"},
      {"list.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n"
                   "property list uint int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n"},
      {"index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n"},
      {"count.stl", stl},
  };
  for (const auto& [name, content] : files) {
    test::write_file(dir / name, content);
    expect_whole_or_refused(dir / name, dir, name);
  }
}

TEST(CommandRobustness, running_out_of_memory_is_an_internal_failure_with_exit_1_and_no_output) {
  // Given an address-space limit far below what 200 x 200 control points per patch need,
  test::TempDir dir;
  const fs::path out = dir / "out.step";
  const std::string command = "ulimit -v 600000; exec '" + test::meshfit_exe().string() + "' fit '" +
                              test::corpus_mesh("bunny00.off").string() + "' --control-points 200 -q -o '" + out.string() + "' 2>'" +
                              (dir / "err").string() + "'";
  // when fitted, then the tool says so and exits 1 (not 3: the input is fine), writing nothing.
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_NE(test::read_file(dir / "err").find("meshfit: error: out of memory"), std::string::npos) << test::read_file(dir / "err");
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace meshfit

#pragma once
//! \file
//! Helpers shared by the tests: temporary folders, running the CLI, the dev corpus.

#include <filesystem>
#include <random>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace meshfit {
enum class MeshFormat;  // meshfit/mesh/polygon_soup.h (not included: its Eigen clashes with resolv.h's _res in httplib users)
}

namespace meshfit::test {

//! A fresh folder under the system temp dir, removed with everything in it on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(std::string_view name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

//! Writes bytes to a file (binary, exact).
void write_file(const std::filesystem::path& path, std::string_view content);
std::string read_file(const std::filesystem::path& path);

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};
//! Runs the built `meshfit` executable with the arguments (each shell-quoted), no stdin.
CliResult run_cli(const std::vector<std::string>& args);

std::filesystem::path meshfit_exe();
//! Folder of the dev corpus (filled by scripts/setup): $MESHFIT_CORPUS_DIR, else the build's
//! MESHFIT_CORPUS_DIR (by default what scripts/corpus-dir printed when the build was configured).
std::filesystem::path corpus_dir();
//! Path of a corpus mesh, e.g. corpus_mesh("fandisk.off"). Fails the test if it is missing.
std::filesystem::path corpus_mesh(const std::string& file_name);
//! The dev set named in DESIGN.md.
std::vector<std::string> dev_corpus();

//! `data` damaged at random: 1 to `max_edits` edits, each a byte changed to any value, the data cut
//! short there, a piece of up to 40 bytes repeated, or a byte changed to one of number syntax.
std::string damaged(std::string data, std::mt19937& random, int max_edits);

//! A file name and the format for every format meshfit reads (binary PLY in both byte orders).
std::vector<std::pair<std::string, MeshFormat>> every_mesh_format();

//! A gtest name for a parameterized test over corpus files: the file's name without its extension,
//! every character gtest does not allow turned into '_' (INSTANTIATE_TEST_SUITE_P's last argument).
struct CorpusTestName {
  template <class ParamInfo>
  std::string operator()(const ParamInfo& info) const {
    return corpus_test_name(info.param);
  }
  static std::string corpus_test_name(const std::string& file_name);
};

//! The fractions a progress callback was given (options' `progress`) are a progress: in [0, 1],
//! never decreasing, about every 1 % (at most 101 steps and the final 1), ending at 1.
void expect_progress(const std::vector<double>& fractions);

//! Runs the command `args` (which must succeed) as it is, with stderr not a terminal: nothing on
//! stderr; with --quiet: nothing on stdout or stderr; with --quiet --progress: a usage error
//! (exit 2). Returns the first run.
CliResult expect_no_progress_unless_forced(const std::vector<std::string>& args);

//! The percentages the CLI's progress lines (stderr with --progress) show for `stage`, in order.
std::vector<int> stage_percentages(const std::string& err, const std::string& stage);

}  // namespace meshfit::test

#pragma once
//! \file
//! Helpers shared by the tests: temporary folders, running the CLI, the dev corpus.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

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
//! Folder of the dev corpus (the cache filled by scripts/setup).
std::filesystem::path corpus_dir();
//! Path of a corpus mesh, e.g. corpus_mesh("fandisk.off"). Fails the test if it is missing.
std::filesystem::path corpus_mesh(const std::string& file_name);
//! The dev set named in DESIGN.md.
std::vector<std::string> dev_corpus();

}  // namespace meshfit::test

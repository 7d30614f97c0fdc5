#include "support/test_support.h"

#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

namespace meshfit::test {
namespace fs = std::filesystem;

TempDir::TempDir() {
  static std::atomic<unsigned> counter{0};
  std::random_device rd;
  path_ = fs::temp_directory_path() /
          ("meshfit-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-" + std::to_string(rd()));
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

void write_file(const fs::path& path, std::string_view content) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  if (!out) throw std::runtime_error("test: cannot write " + path.string());
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

static std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  return q + "'";
}

CliResult run_cli(const std::vector<std::string>& args) {
  TempDir dir;
  std::string cmd = shell_quote(meshfit_exe().string());
  for (const auto& a : args) {
    cmd += ' ';
    cmd += shell_quote(a);
  }
  cmd += " </dev/null >";
  cmd += shell_quote((dir / "out").string());
  cmd += " 2>";
  cmd += shell_quote((dir / "err").string());
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = read_file(dir / "out");
  r.err = read_file(dir / "err");
  return r;
}

fs::path meshfit_exe() { return MESHFIT_EXE; }

fs::path corpus_dir() {
  if (const char* env = std::getenv("MESHFIT_CORPUS_DIR")) return env;
  return MESHFIT_CORPUS_DIR;
}

fs::path corpus_mesh(const std::string& file_name) {
  const fs::path p = corpus_dir() / file_name;
  if (!fs::is_regular_file(p)) {
    ADD_FAILURE() << "dev corpus mesh " << p << " is missing: run scripts/setup";
  }
  return p;
}

std::vector<std::string> dev_corpus() {
  return {"fandisk.off", "elephant.off", "knot1.off",   "mushroom.off", "cylinder.off",  "holes.off",
          "bunny00.off", "femur.off",    "blade.off",   "sphere966.off", "bones.off", "mesh_with_border.off"};
}

}  // namespace meshfit::test

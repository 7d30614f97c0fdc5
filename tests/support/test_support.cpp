#include "support/test_support.h"

#include "meshfit/mesh/polygon_soup.h"

#include <array>
#include <cctype>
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

std::string damaged(std::string data, std::mt19937& random, int max_edits) {
  const int n_edits = 1 + static_cast<int>(random() % static_cast<unsigned>(max_edits));
  for (int e = 0; e < n_edits && !data.empty(); ++e) {
    const std::size_t at = random() % data.size();
    switch (random() % 4) {
      case 0: data[at] = static_cast<char>(random() % 256); break;
      case 1: data.resize(at); break;
      case 2: data.insert(at, data.substr(at, random() % 40)); break;
      default: data[at] = "0123456789-.e \n/#"[random() % 16]; break;
    }
  }
  return data;
}

std::vector<std::pair<std::string, MeshFormat>> every_mesh_format() {
  return {{"m.obj", MeshFormat::obj},           {"m.off", MeshFormat::off},           {"a.ply", MeshFormat::ply_ascii},
          {"l.ply", MeshFormat::ply_binary_le}, {"b.ply", MeshFormat::ply_binary_be}, {"a.stl", MeshFormat::stl_ascii},
          {"b.stl", MeshFormat::stl_binary}};
}

std::string CorpusTestName::corpus_test_name(const std::string& file_name) {
  std::string name = file_name.substr(0, file_name.find('.'));
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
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

void expect_progress(const std::vector<double>& fractions) {
  ASSERT_FALSE(fractions.empty());
  for (std::size_t i = 0; i < fractions.size(); ++i) {
    EXPECT_GE(fractions[i], 0.0);
    EXPECT_LE(fractions[i], 1.0);
    if (i > 0) {
      EXPECT_GE(fractions[i], fractions[i - 1]) << "step " << i;
    }
  }
  EXPECT_EQ(fractions.back(), 1.0);
  EXPECT_LE(fractions.size(), 102u);
}

std::vector<int> stage_percentages(const std::string& err, const std::string& stage) {
  std::vector<int> percentages;
  std::size_t begin = 0;
  while (begin < err.size()) {
    std::size_t end = err.find_first_of("\r\n", begin);
    if (end == std::string::npos) end = err.size();
    std::string line = err.substr(begin, end - begin);
    begin = end + 1;
    if (line.rfind("\033[K", 0) == 0) line.erase(0, 3);
    if (line.rfind(stage + " ", 0) != 0) continue;
    const std::size_t percent = line.find('%');
    if (percent == std::string::npos) continue;
    std::size_t digits = percent;
    while (digits > 0 && std::isdigit(static_cast<unsigned char>(line[digits - 1]))) --digits;
    if (digits < percent) percentages.push_back(std::stoi(line.substr(digits, percent - digits)));
  }
  return percentages;
}

CliResult expect_no_progress_unless_forced(const std::vector<std::string>& args) {
  const CliResult plain = run_cli(args);
  EXPECT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(plain.err, "");
  std::vector<std::string> quiet = args;
  quiet.push_back("--quiet");
  const CliResult silent = run_cli(quiet);
  EXPECT_EQ(silent.exit_code, 0) << silent.err;
  EXPECT_EQ(silent.err, "");
  EXPECT_EQ(silent.out, "");
  quiet.push_back("--progress");
  EXPECT_EQ(run_cli(quiet).exit_code, 2);
  return plain;
}

}  // namespace meshfit::test

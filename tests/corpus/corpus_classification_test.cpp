// Every file of the dev corpus (Debian's libcgal-demo meshes, where scripts/corpus-dir says)
// classified in corpus-classification.tsv: fits, refused (deliberately broken or not a surface),
// or known-failure (should fit, does not yet), and each file tested against its line.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <set>

#include "fit_verdict.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

std::vector<test::Classification> classification() {
  static const std::vector<test::Classification> c = test::read_classification(MESHFIT_CORPUS_CLASSIFICATION);
  return c;
}

std::vector<std::string> classified_names() {
  std::vector<std::string> names;
  for (const auto& c : classification()) names.push_back(c.name);
  return names;
}

TEST(CorpusClassification, every_corpus_file_has_one_line_and_every_line_a_file) {
  std::set<std::string> files, lines;
  for (const auto& e : std::filesystem::directory_iterator(test::corpus_dir()))
    if (e.is_regular_file() && !e.path().filename().string().starts_with(".")) files.insert(e.path().filename().string());
  for (const auto& c : classification()) EXPECT_TRUE(lines.insert(c.name).second) << c.name << " is classified twice (line " << c.line << ")";
  for (const auto& f : files) EXPECT_TRUE(lines.contains(f)) << f << " is in the corpus but not classified";
  for (const auto& l : lines) EXPECT_TRUE(files.contains(l)) << l << " is classified but not in " << test::corpus_dir();
  EXPECT_EQ(files.size(), 143u) << "libcgal-demo's data/meshes has 143 OFF, PLY and STL files: run scripts/setup";
}

class CorpusFile : public ::testing::TestWithParam<std::string> {};

TEST_P(CorpusFile, meets_its_classification) {
  const auto all = classification();
  const auto c = std::find_if(all.begin(), all.end(), [&](const test::Classification& x) { return x.name == GetParam(); });
  ASSERT_NE(c, all.end());
  test::expect_classification_holds(*c, test::corpus_mesh(c->name));
}

// The whole file name (sphere.off and sphere.ply are two files), every character gtest does not
// allow turned into '_'.
std::string file_test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string s = info.param;
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(Corpus, CorpusFile, ::testing::ValuesIn(classified_names()), file_test_name);

}  // namespace
}  // namespace meshfit

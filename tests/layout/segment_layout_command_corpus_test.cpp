// `meshfit segment` with layout outputs on dev-corpus meshes: the outputs agree with the layout.

#include <gtest/gtest.h>

#include "segment_layout_check.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

class SegmentLayoutCommandCorpus : public testing::TestWithParam<std::string> {};

TEST_P(SegmentLayoutCommandCorpus, outputs_agree_with_the_layout) {
  test::expect_consistent_segment_outputs(test::corpus_mesh(GetParam()).string());
}

INSTANTIATE_TEST_SUITE_P(Corpus, SegmentLayoutCommandCorpus, testing::Values("fandisk.off", "sphere966.off", "mesh_with_border.off"), test::CorpusTestName{});

}  // namespace
}  // namespace meshfit

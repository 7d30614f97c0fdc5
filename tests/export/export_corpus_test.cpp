// Every dev-corpus mesh through the automatic pipeline (segment, quadrangulate, fit) and the
// export, read back with OpenCASCADE (check_cad_export).

#include <gtest/gtest.h>

#include <algorithm>

#include "export_check.h"
#include "support/test_support.h"
#include "meshfit/fit/fit_input.h"
#include "meshfit/fit/deviation.h"
#include "meshfit/fit/fit_patches.h"
#include "support/fit_check.h"
#include "meshfit/layout/quadrangulate.h"
#include "meshfit/layout/segment_layout.h"
#include "meshfit/mesh/load_mesh.h"

namespace meshfit {
namespace {

class ExportCorpus : public ::testing::TestWithParam<std::string> {};

TEST_P(ExportCorpus, fitted_network_reads_back_valid_with_the_reported_deviation) {
  const LoadedMesh loaded = load_mesh_or_throw(test::corpus_mesh(GetParam()).string());
  const auto mesh = std::make_shared<const SurfaceMesh>(loaded.build.mesh);
  SegmentedLayout segmented = segment_layout(mesh);
  PatchLayout& layout = segmented.rough.layout;
  quadrangulate(layout);
  const CutLayout cut = layout.cut();
  const FitInput input = fit_input_from_layout(layout, cut);
  const FitResult fitted = fit_patches(cut.mesh, input, {.control_points = 6});
  EXPECT_EQ(fitted.report.c0_gap, 0.0);
  test::TempDir dir;
  // Every vertex's distance agrees within 1e-9 of the diagonal, on the folded patches of these
  // coarse fits too (see check_cad_export).
  test::check_cad_export(cut.mesh, input, fitted.network, dir.path());
  // And the STEP file it wrote, measured by the independent checker.
  const std::vector<double> d = vertex_deviation(cut.mesh, input, fitted.network);
  const double largest = d.empty() ? 0.0 : *std::max_element(d.begin(), d.end());
  test::expect_step_matches_fit(dir / "check.step", test::check_mesh(cut.mesh), input.n_patches(), largest / fitted.report.diagonal);
}

INSTANTIATE_TEST_SUITE_P(DevCorpus, ExportCorpus, ::testing::ValuesIn(test::dev_corpus()), test::CorpusTestName{});

}  // namespace
}  // namespace meshfit

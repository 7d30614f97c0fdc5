// `meshfit fit` with default options on every dev-corpus mesh, its STEP and IGES files measured by
// the independent checker (support/cad_checker.h: OpenCASCADE's readers and projections, no code of
// the fitter), against bounds that come from what the README promises.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "support/fit_check.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

//! The README: "with these defaults every dev-corpus mesh fits within 0.62 % of the diagonal" (the
//! largest value that rounds to it).
constexpr double max_mesh_to_surface = 6.25e-3;
//! The README: "the surfaces stay within 4 % of the diagonal of the mesh" (surface -> mesh, by the
//! checker's dense samples of every face).
constexpr double max_surface_to_mesh = 4e-2;

class FitCorpusCheck : public ::testing::TestWithParam<std::string> {};

TEST_P(FitCorpusCheck, the_written_step_and_iges_files_meet_the_readmes_bounds) {
  test::TempDir dir;
  const std::filesystem::path mesh_file = test::corpus_mesh(GetParam());
  const test::CliResult r = test::run_cli({"fit", mesh_file.string(), "-o", (dir / "out.step").string(), "-o", (dir / "out.igs").string(),
                                           "--report", (dir / "r.json").string(), "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json report = nlohmann::json::parse(test::read_file(dir / "r.json"));
  const double reported = report["deviation"]["max_relative"].get<double>();
  const std::size_t patches = report["patches"].get<std::size_t>();

  const test::CheckMesh mesh = test::check_mesh_from_file(mesh_file);
  const test::CadCheck step = test::expect_step_matches_fit(dir / "out.step", mesh, patches, reported);
  std::cout << GetParam() << " STEP: " << step.summary() << "\n";
  EXPECT_LE(step.mesh_to_surface_max, max_mesh_to_surface) << "limit " << max_mesh_to_surface;
  EXPECT_LE(reported, max_mesh_to_surface) << "the report's deviation; limit " << max_mesh_to_surface;
  EXPECT_LE(step.surface_to_mesh_max, max_surface_to_mesh) << "limit " << max_surface_to_mesh;

  // Patch count: the layout is the dual of the tiles (paper §2.3), so on a closed surface whose
  // triangle patches all pair up Euler's formula gives tiles - chi quads; a left-over triangle adds
  // at most three (split into three quads); boundary tiles only lower the count. The bound keeps the
  // quadrangulation from multiplying patches (strips of splits running on through every quad).
  const auto& q = report["quadrangulation"];
  const long long left_over = q["triangles_before"].get<long long>() - 2 * q["pairs_merged"].get<long long>();
  const long long most = report["tiles"].get<long long>() - test::mesh_topology(mesh).euler_characteristic + 3 * left_over;
  EXPECT_GE(patches, 1u);
  EXPECT_LE(static_cast<long long>(patches), most) << "limit tiles - chi + 3 x left-over triangles = " << most;

  const test::CadCheck iges = test::check_cad_file(dir / "out.igs", mesh);
  SCOPED_TRACE("IGES: " + iges.summary());
  ASSERT_TRUE(iges.read);
  EXPECT_EQ(iges.faces, patches);
  EXPECT_NEAR(iges.mesh_to_surface_max, step.mesh_to_surface_max, test::projection_agreement * step.mesh_to_surface_max);
  EXPECT_NEAR(iges.surface_to_mesh_max, step.surface_to_mesh_max, test::projection_agreement * step.surface_to_mesh_max);
}

INSTANTIATE_TEST_SUITE_P(DevCorpus, FitCorpusCheck, ::testing::ValuesIn(test::dev_corpus()), test::CorpusTestName{});

}  // namespace
}  // namespace meshfit

// `meshfit fit` with default options on every dev-corpus mesh, its STEP and IGES files measured by
// the independent checker (support/cad_checker.h: OpenCASCADE's readers and projections, no code of
// the fitter), against bounds that come from what the README promises.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "support/cad_checker.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

//! The README: "with these defaults every dev-corpus mesh fits within 0.62 % of the diagonal" (the
//! largest value that rounds to it).
constexpr double max_mesh_to_surface = 6.25e-3;
//! The report's deviation is each vertex's distance to the surfaces of its own patches; the
//! checker's, to the nearest face of the file, which is never farther (it is nearer where a thin
//! part or another component passes close by): the report may exceed the checker's figure, never
//! fall below it by more than the two projections' disagreement, this fraction of it.
constexpr double projection_agreement = 0.02;
//! Neighbours share their boundary control points, so the read-back faces meet along their shared
//! edges up to the p-curves' own accuracy (exact C0 in the model; the README's "C0 gap 0").
constexpr double max_seam_gap = 1e-6;

//! Closed components of a triangle mesh (every edge in two triangles) and whether it has a boundary.
struct MeshTopology {
  std::size_t components = 0, closed_components = 0;
  bool has_boundary = false;
};

MeshTopology topology(const test::CheckMesh& mesh) {
  std::vector<int> parent(mesh.points.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[static_cast<std::size_t>(v)] != v) v = parent[static_cast<std::size_t>(v)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(v)])];
    return v;
  };
  std::map<std::pair<int, int>, int> edge_count;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>((k + 1) % 3)];
      ++edge_count[{std::min(a, b), std::max(a, b)}];
      parent[static_cast<std::size_t>(find(a))] = find(b);
    }
  std::map<int, bool> open;  // per component root: has a boundary edge
  for (const auto& t : mesh.triangles) open.emplace(find(t[0]), false);
  for (const auto& [edge, count] : edge_count)
    if (count == 1) open[find(edge.first)] = true;
  MeshTopology r;
  r.components = open.size();
  for (const auto& [root, is_open] : open) {
    if (!is_open) ++r.closed_components;
    r.has_boundary = r.has_boundary || is_open;
  }
  return r;
}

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
  const MeshTopology topo = topology(mesh);
  const test::CadCheck step = test::check_cad_file(dir / "out.step", mesh);
  SCOPED_TRACE("STEP: " + step.summary());
  std::cout << GetParam() << " STEP: " << step.summary() << "\n";
  ASSERT_TRUE(step.read);
  EXPECT_TRUE(step.valid);
  EXPECT_EQ(step.faces, patches);
  // A closed mesh is a closed solid, an open one a shell whose free edges are the mesh boundary.
  EXPECT_EQ(step.solids, topo.closed_components);
  EXPECT_EQ(step.free_edges == 0, !topo.has_boundary) << step.free_edges << " free edges";
  EXPECT_LE(step.mesh_to_surface_max, max_mesh_to_surface) << "limit " << max_mesh_to_surface;
  EXPECT_LE(reported, max_mesh_to_surface) << "the report's deviation; limit " << max_mesh_to_surface;
  EXPECT_GE(reported, (1 - projection_agreement) * step.mesh_to_surface_max) << "the report's deviation against the checker's";
  EXPECT_LE(step.seam_gap_max, max_seam_gap) << "limit " << max_seam_gap;
  EXPECT_GT(step.seam_samples, 0u);

  const test::CadCheck iges = test::check_cad_file(dir / "out.igs", mesh);
  SCOPED_TRACE("IGES: " + iges.summary());
  ASSERT_TRUE(iges.read);
  EXPECT_EQ(iges.faces, patches);
  EXPECT_NEAR(iges.mesh_to_surface_max, step.mesh_to_surface_max, projection_agreement * step.mesh_to_surface_max);
  EXPECT_NEAR(iges.surface_to_mesh_max, step.surface_to_mesh_max, projection_agreement * step.surface_to_mesh_max);
}

INSTANTIATE_TEST_SUITE_P(DevCorpus, FitCorpusCheck, ::testing::ValuesIn(test::dev_corpus()),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                           std::string name = param.param.substr(0, param.param.find('.'));
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

}  // namespace
}  // namespace meshfit

// The generated CAD meshes (support/cad_meshes.h), each classified in cad-mesh-classification.tsv
// and tested against its line, and the generator's own promises: binary STL, deterministic, closed.

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "fit_verdict.h"
#include "support/cad_checker.h"
#include "support/cad_meshes.h"
#include "support/fit_check.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

std::vector<test::Classification> classification() {
  static const std::vector<test::Classification> c = test::read_classification(MESHFIT_CAD_MESH_CLASSIFICATION);
  return c;
}

std::vector<std::string> spec_names() {
  std::vector<std::string> names;
  for (const auto& s : test::cad_mesh_specs()) names.push_back(s.name);
  return names;
}

TEST(CadMeshes, there_are_at_least_30_and_each_has_one_line) {
  const auto names = spec_names();
  EXPECT_GE(names.size(), 30u);
  std::set<std::string> lines;
  for (const auto& c : classification()) EXPECT_TRUE(lines.insert(c.name).second) << c.name << " is classified twice";
  for (const auto& n : names) EXPECT_TRUE(lines.contains(n)) << n << " is generated but not classified";
  for (const auto& l : lines) EXPECT_TRUE(std::find(names.begin(), names.end(), l) != names.end()) << l << " is classified but not generated";
}

class CadMesh : public ::testing::TestWithParam<std::string> {};

test::CadMeshSpec spec_of(const std::string& name) {
  for (const auto& s : test::cad_mesh_specs())
    if (s.name == name) return s;
  ADD_FAILURE() << "no cad mesh " << name;
  return {};
}

TEST_P(CadMesh, is_a_closed_stl_that_meets_its_classification) {
  const test::CadMeshSpec spec = spec_of(GetParam());
  const test::CadTriangles mesh = test::make_cad_mesh(spec);
  test::TempDir dir;
  const auto stl = dir / (spec.name + ".stl");
  test::write_binary_stl(mesh, spec.name, stl);
  // Binary STL: header, count, 50 bytes a triangle.
  EXPECT_EQ(std::filesystem::file_size(stl), 84 + 50 * mesh.triangles.size());
  // Read back by meshfit (coincident vertices merged): closed, one component per body.
  const test::CheckMesh read = test::check_mesh_from_file(stl);
  const test::MeshTopology topo = test::mesh_topology(read);
  EXPECT_FALSE(topo.has_boundary) << "a solid's tessellation is closed";
  EXPECT_EQ(topo.closed_components, spec.solid == "multi-body" ? 2u : 1u);
  const auto all = classification();
  const auto c = std::find_if(all.begin(), all.end(), [&](const test::Classification& x) { return x.name == spec.name; });
  ASSERT_NE(c, all.end()) << spec.name << " is not classified";
  test::expect_classification_holds(*c, stl);
}

INSTANTIATE_TEST_SUITE_P(Generated, CadMesh, ::testing::ValuesIn(spec_names()), test::CorpusTestName{});

TEST(CadMeshes, the_same_name_gives_the_same_triangles_and_fine_is_finer) {
  const auto specs = test::cad_mesh_specs();
  const test::CadTriangles a = test::make_cad_mesh(specs[0]), b = test::make_cad_mesh(specs[0]), f = test::make_cad_mesh(specs[1]);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_FALSE(specs[0].fine);
  EXPECT_TRUE(specs[1].fine);
  EXPECT_GT(f.triangles.size(), 2 * a.triangles.size());
}

}  // namespace
}  // namespace meshfit

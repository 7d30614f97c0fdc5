#include "meshfit/export/network_obj.h"

#include <gtest/gtest.h>

#include "export_check.h"
#include "meshfit/core/error.h"
#include "meshfit/mesh/read_mesh.h"
#include "meshfit/mesh/topology.h"
#include "support/test_support.h"

namespace meshfit {
namespace {

using test::cube_network;
using test::fit_test_network;
using test::grid_network;

SurfaceMesh mesh_of(const PolygonSoup& soup) {
  std::vector<std::array<std::int32_t, 3>> tris;
  for (std::size_t f = 0; f < soup.n_faces(); ++f) {
    const auto face = soup.face(f);
    tris.push_back({static_cast<std::int32_t>(face[0]), static_cast<std::int32_t>(face[1]), static_cast<std::int32_t>(face[2])});
  }
  return SurfaceMesh::from_triangles(soup.positions, tris);
}

double signed_volume(const SurfaceMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles())
    v += m.positions()[static_cast<std::size_t>(t[0])].dot(m.positions()[static_cast<std::size_t>(t[1])].cross(m.positions()[static_cast<std::size_t>(t[2])]));
  return v / 6;
}

TEST(NetworkObj, closed_network_gives_a_closed_outward_mesh_on_the_surfaces) {
  const auto f = fit_test_network(cube_network(4, true));
  const int r = 5;
  const NetworkTessellation t = tessellate_network(f.network, f.input.patch_sides, r);
  // Shared boundary samples: 8 corners, 12 curves with r - 1 inner samples, 6 patches with (r - 1)^2.
  EXPECT_EQ(t.soup.n_vertices(), 8u + 12u * (r - 1) + 6u * (r - 1) * (r - 1));
  EXPECT_EQ(t.soup.n_faces(), 6u * 2 * r * r);
  // A valid oriented manifold without boundary (from_triangles throws otherwise), normals outward.
  const SurfaceMesh m = mesh_of(t.soup);
  EXPECT_TRUE(boundary_loops(m).empty());
  EXPECT_GT(signed_volume(m), 0.0);
  // Every vertex of a patch's triangles lies on that patch's surface.
  for (std::size_t tri = 0; tri < t.soup.n_faces(); ++tri)
    for (const std::int64_t v : t.soup.face(tri)) {
      const Vec3& x = t.soup.positions[static_cast<std::size_t>(v)];
      EXPECT_LT(closest_point(f.network.patches[t.face_patch[tri]], x).distance, 1e-12);
    }
}

TEST(NetworkObj, open_network_has_the_mesh_boundary_and_obj_reads_back) {
  const test::TempDir dir;
  const auto f = fit_test_network(grid_network(8, 8, 2, 2, [](double x, double y) { return x * y; }));
  write_network_obj(dir / "grid.obj", f.network, f.input.patch_sides, 4);
  const PolygonSoup back = read_mesh(dir / "grid.obj");
  const NetworkTessellation t = tessellate_network(f.network, f.input.patch_sides, 4);
  ASSERT_EQ(back.n_vertices(), t.soup.n_vertices());
  ASSERT_EQ(back.n_faces(), t.soup.n_faces());
  EXPECT_EQ(back.positions, t.soup.positions) << "positions round-trip bitwise";
  EXPECT_EQ(back.face_indices, t.soup.face_indices);
  EXPECT_EQ(boundary_loops(mesh_of(back)).size(), 1u);
  const std::string text = test::read_file(dir / "grid.obj");
  for (int p = 0; p < 4; ++p) EXPECT_NE(text.find("\ng patch_" + std::to_string(p) + "\n"), std::string::npos);
}

TEST(NetworkObj, refuses_a_resolution_below_one) {
  const auto f = fit_test_network(grid_network(4, 4, 1, 1));
  EXPECT_THROW(tessellate_network(f.network, f.input.patch_sides, 0), InvalidInputError);
}

}  // namespace
}  // namespace meshfit

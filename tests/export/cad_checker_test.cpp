// The independent CAD checker (tests/support/cad_checker.h) on shapes made with OpenCASCADE alone,
// whose distances and angles are known: it must be right before the corpus tests rely on it.

#include "support/cad_checker.h"

#include <BRepPrimAPI_MakeBox.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <STEPControl_Writer.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <gtest/gtest.h>

#include <cmath>

#include "support/test_support.h"

namespace meshfit {
namespace {

constexpr double lx = 1, ly = 2, lz = 3;

//! The box [0, lx] x [0, ly] x [0, lz] as 12 triangles on its faces, moved by (0, 0, dz).
test::CheckMesh box_mesh(double dz = 0) {
  test::CheckMesh m;
  for (int i = 0; i < 8; ++i) m.points.push_back({(i & 1) * lx, ((i >> 1) & 1) * ly, ((i >> 2) & 1) * lz + dz});
  // Two triangles per face (orientation does not matter to distances).
  const int quads[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

void write_step(const TopoDS_Shape& shape, const std::filesystem::path& path) {
  STEPControl_Writer writer;
  ASSERT_EQ(writer.Transfer(shape, STEPControl_AsIs), IFSelect_RetDone);
  ASSERT_EQ(writer.Write(path.string().c_str()), IFSelect_RetDone);
}

TEST(CadChecker, a_box_and_its_own_triangles_are_zero_apart_and_meet_at_right_angles) {
  test::TempDir dir;
  write_step(BRepPrimAPI_MakeBox(lx, ly, lz).Shape(), dir / "box.step");
  const test::CadCheck c = test::check_cad_file(dir / "box.step", box_mesh());
  ASSERT_TRUE(c.read);
  EXPECT_TRUE(c.valid);
  EXPECT_EQ(c.faces, 6u);
  EXPECT_EQ(c.solids, 1u);
  EXPECT_EQ(c.closed_shells, 1u);
  EXPECT_EQ(c.free_edges, 0u);
  EXPECT_LT(c.mesh_to_surface_max, 1e-12);
  EXPECT_LT(c.surface_to_mesh_max, 1e-12);
  EXPECT_EQ(c.seam_samples, 12u * test::CadCheckOptions{}.edge_samples);
  EXPECT_LT(c.seam_gap_max, 1e-12);
  EXPECT_NEAR(c.seam_angle_median, 90, 1e-9);
  EXPECT_NEAR(c.seam_angle_max, 90, 1e-9);
}

TEST(CadChecker, measures_both_directions_of_a_known_offset) {
  // Given the box's triangles moved up by h: the top vertices are h above the top face (the bottom
  // ones lie on the side faces), and the bottom face is h below the triangles' bottom.
  const double h = 0.1, diagonal = std::sqrt(lx * lx + ly * ly + lz * lz);  // of the moved triangles
  test::TempDir dir;
  write_step(BRepPrimAPI_MakeBox(lx, ly, lz).Shape(), dir / "box.step");
  const test::CadCheck c = test::check_cad_file(dir / "box.step", box_mesh(h));
  EXPECT_NEAR(c.mesh_to_surface_max * diagonal, h, 1e-12);
  EXPECT_NEAR(c.surface_to_mesh_max * diagonal, h, 1e-12);
}

TEST(CadChecker, an_open_face_has_its_sides_as_free_edges_and_no_solid) {
  test::TempDir dir;
  TopExp_Explorer e(BRepPrimAPI_MakeBox(lx, ly, lz).Shape(), TopAbs_FACE);
  write_step(TopoDS::Face(e.Current()), dir / "face.step");
  const test::CadCheck c = test::check_cad_file(dir / "face.step", box_mesh());
  ASSERT_TRUE(c.read);
  EXPECT_EQ(c.faces, 1u);
  EXPECT_EQ(c.solids, 0u);
  EXPECT_EQ(c.free_edges, 4u);
  EXPECT_EQ(c.seam_samples, 0u);
  // Most of the box's vertices are far from the one face; none is nearer than the face allows.
  EXPECT_GT(c.mesh_to_surface_max, 0.1);
  EXPECT_LT(c.surface_to_mesh_max, 1e-12);
}

}  // namespace
}  // namespace meshfit

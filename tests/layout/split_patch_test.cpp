#include "meshfit/layout/split_patch.h"

#include <gtest/gtest.h>

#include "layout/layout_test_util.h"

namespace meshfit {
namespace {

using test::expect_same_layout;
using test::expect_valid_cover;
using test::grid_vertex;

SurfacePoint at(Vertex v) { return SurfacePoint::at_vertex(v); }

}  // namespace

TEST(SplitPatch, a_quad_into_two_quads) {
  const int n = 8;
  PatchLayout l = test::one_quad(n);
  const PatchLayout before = l;
  // Given the middles of the bottom and the top side
  const SurfacePoint a = at(grid_vertex(n, 4, 0)), b = at(grid_vertex(n, 4, n));
  // when the quad is split between them
  const SplitResult r = split_patch(l, PatchId(0), a, b);
  // then both points are new corners, their curves are split, and there are two quads
  ASSERT_EQ(r.new_corners.size(), 2u);
  EXPECT_TRUE(same_point(l.base(), l.corner(r.new_corners[0]).point, a));
  EXPECT_TRUE(same_point(l.base(), l.corner(r.new_corners[1]).point, b));
  EXPECT_EQ(l.n_alive_corners(), before.n_alive_corners() + 2);
  EXPECT_EQ(l.n_alive_curves(), before.n_alive_curves() + 3);
  EXPECT_EQ(l.n_alive_patches(), 2u);
  EXPECT_EQ(r.kept, PatchId(0));
  EXPECT_TRUE(l.patch(r.kept).is_quad());
  EXPECT_TRUE(l.patch(r.added).is_quad());
  EXPECT_EQ(l.curve(r.curve).start, r.new_corners[1]);
  EXPECT_EQ(l.curve(r.curve).end, r.new_corners[0]);
  // The new curve is the straight line x = 1/2 (the plane curve through its ends and middle).
  EXPECT_TRUE(r.smoothed);
  for (const SurfacePoint& p : l.curve(r.curve).path) EXPECT_NEAR(p.position(l.base()).x(), 0.5, 1e-12);
  expect_valid_cover(l);
}

TEST(SplitPatch, corner_to_corner_makes_two_triangles) {
  PatchLayout l = test::four_quads(8);
  const SurfacePoint sw = l.corner(CornerId(0)).point, mid = l.corner(CornerId(8)).point;
  const SplitResult r = split_patch(l, PatchId(0), sw, mid);
  EXPECT_TRUE(r.new_corners.empty());
  EXPECT_TRUE(l.patch(PatchId(0)).is_triangle());
  EXPECT_TRUE(l.patch(r.added).is_triangle());
  // Untouched patches keep their ids and sides.
  const PatchLayout original = test::four_quads(8);
  for (std::size_t p = 1; p < 4; ++p) EXPECT_EQ(l.patches()[p].sides, original.patches()[p].sides);
  expect_valid_cover(l);
}

TEST(SplitPatch, the_neighbouring_triangle_becomes_a_quad) {
  PatchLayout l = test::two_triangles(8);
  // Given the lower-left triangle, from its corner (0, 0) to an inner point of the diagonal
  const auto& diagonal = l.curve(CurveId(0)).path;
  const SurfacePoint x = diagonal[diagonal.size() / 2];
  const SplitResult r = split_patch(l, PatchId(0), l.corner(CornerId(0)).point, x);
  // then the diagonal is split at a new corner and the triangle across it is a quad
  ASSERT_EQ(r.new_corners.size(), 1u);
  EXPECT_EQ(r.split_curves, std::vector<CurveId>{CurveId(0)});
  EXPECT_EQ(l.curve(CurveId(0)).end, r.new_corners[0]);
  EXPECT_EQ(l.curve(r.split_off[0]).start, r.new_corners[0]);
  EXPECT_TRUE(l.patch(PatchId(1)).is_quad());
  EXPECT_TRUE(l.patch(PatchId(0)).is_triangle());
  EXPECT_TRUE(l.patch(r.added).is_triangle());
  expect_valid_cover(l);
}

TEST(SplitPatch, on_a_sphere_a_corner_inside_an_edge_is_shared_with_the_neighbour) {
  // Given an octant of the octahedral layout, from one corner to the point of the opposite side
  // nearest its middle that lies inside an edge (the curves are plane-walked)
  PatchLayout l = test::octahedron(3);
  const Patch& p = l.patch(PatchId(0));
  const CornerId from = l.side_start(p.sides[0]);
  const CurveId opposite = p.sides[1].curve;
  const auto& path = l.curve(opposite).path;
  std::size_t mid = 0;
  for (std::size_t i = 1; i + 1 < path.size(); ++i)
    if (!path[i].is_vertex() && (mid == 0 || std::abs(double(i) - double(path.size()) / 2) < std::abs(double(mid) - double(path.size()) / 2)))
      mid = i;
  ASSERT_GT(mid, 0u);
  const Curve before = l.curve(opposite);
  const PatchId across = before.left == PatchId(0) ? before.right : before.left;
  const SplitResult r = split_patch(l, PatchId(0), l.corner(from).point, path[mid]);
  // then the new corner is that edge point, the octant is two triangles and the one across a quad
  ASSERT_EQ(r.new_corners.size(), 1u);
  EXPECT_FALSE(l.corner(r.new_corners[0]).point.is_vertex());
  EXPECT_TRUE(l.patch(PatchId(0)).is_triangle());
  EXPECT_TRUE(l.patch(r.added).is_triangle());
  EXPECT_TRUE(l.patch(across).is_quad());
  // The new curve lies on the sphere's surface between its ends (it is a path on the mesh).
  EXPECT_GE(l.curve(r.curve).path.size(), 3u);
  expect_valid_cover(l);
}

TEST(SplitPatch, positions_are_snapped_to_the_boundary) {
  const int n = 8;
  PatchLayout l = test::one_quad(n);
  const SplitResult r = split_patch(l, PatchId(0), Vec3(0.5, -0.01, 0), Vec3(0.51, 1.0, 0.02));
  EXPECT_NEAR(r.snap_distance_a, 0.01, 1e-12);
  EXPECT_NEAR(r.snap_distance_b, std::hypot(0.01, 0.02), 1e-12);
  EXPECT_TRUE(same_point(l.base(), l.corner(r.new_corners[0]).point, at(grid_vertex(n, 4, 0))));
  expect_valid_cover(l);
  PatchLayout other = test::one_quad(n);
  EXPECT_THROW(split_patch(other, PatchId(0), Vec3(0.5, 0.5, 0), Vec3(0.5, 1, 0)), InvalidInputError);  // the centre is far from the boundary
}

TEST(SplitPatch, refusals_leave_the_layout_unchanged) {
  const int n = 8;
  auto expect_refused = [](PatchLayout l, PatchId p, const SurfacePoint& a, const SurfacePoint& b, const std::string& part) {
    const PatchLayout before = l;
    try {
      split_patch(l, p, a, b);
      ADD_FAILURE() << "split";
    } catch (const EditRefused& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
    expect_same_layout(before, l);
  };
  // Two points of one side.
  expect_refused(test::one_quad(n), PatchId(0), at(grid_vertex(n, 2, 0)), at(grid_vertex(n, 6, 0)), "both lie on side 0");
  // A corner and a point of a side starting there.
  expect_refused(test::one_quad(n), PatchId(0), at(grid_vertex(n, 0, 0)), at(grid_vertex(n, 3, 0)), "both lie on side");
  // A quad split across the middle of an inner side makes its neighbour a pentagon.
  expect_refused(test::four_quads(n), PatchId(0), at(grid_vertex(n, 2, 0)), at(grid_vertex(n, 2, n / 2)), "5 sides");
  // Points off the boundary are bad input.
  PatchLayout l = test::one_quad(n);
  EXPECT_THROW(split_patch(l, PatchId(0), at(grid_vertex(n, 4, 4)), at(grid_vertex(n, 4, 0))), InvalidInputError);
  EXPECT_THROW(split_patch(l, PatchId(3), at(grid_vertex(n, 4, 4)), at(grid_vertex(n, 4, 0))), InvalidInputError);
}

}  // namespace meshfit

#include "meshfit/layout/edit_curve.h"

#include <gtest/gtest.h>

#include "edit_test_util.h"

namespace meshfit {
namespace {

using test::grid_vertex;

// The first interior curve of the layout.
CurveId interior_curve(const PatchLayout& l) {
  for (std::size_t k = 0; k < l.curves().size(); ++k)
    if (l.curves()[k].alive && !l.curves()[k].on_mesh_boundary()) return CurveId(k);
  return CurveId();
}

// Only curve k changed.
void expect_only_curve_changed(const PatchLayout& before, const PatchLayout& after, CurveId k) {
  PatchLayout restored = after;
  restored.set_path(k, before.curve(k).path);
  test::expect_same_layout(restored, before);
}

TEST(RerouteCurve, through_a_point_on_a_flat_grid) {
  // Given the four quads; the curve from the centre to (1/2, 0)
  PatchLayout l = test::four_quads(8);
  const PatchLayout before = l;
  CurveId k;
  for (std::size_t i = 0; i < l.curves().size(); ++i) {
    const Curve& c = l.curves()[i];
    if ((c.start == CornerId(8) && c.end == CornerId(1)) || (c.start == CornerId(1) && c.end == CornerId(8))) k = CurveId(i);
  }
  ASSERT_TRUE(k.valid());
  const Vec3 p(0.385, 0.26, 0);
  reroute_curve(l, k, p);
  EXPECT_LT(test::distance_to_path(l, k, p), test::longest_edge(l.base()));
  EXPECT_EQ(test::distance_to_path(l, k, l.base().position(grid_vertex(8, 3, 2))), 0.0);  // through the snapped vertex
  expect_only_curve_changed(before, l, k);
  test::expect_valid_cover(l);
}

TEST(RerouteCurve, on_a_sphere_the_plane_through_the_ends_and_the_point) {
  PatchLayout l = test::octahedron(3);
  const SurfaceMesh& m = l.base();
  const PatchLayout before = l;
  const CurveId k = interior_curve(l);
  const Curve& c = l.curve(k);
  const Vec3 a = m.position(test::corner_vertex(l, c.start)), b = m.position(test::corner_vertex(l, c.end));
  // A point off the great circle, on the side of the curve's left patch.
  const Vec3 p = m.position(test::nearest_vertex(m, ((a + b).normalized() + 0.25 * a.cross(b).normalized()).normalized()));
  reroute_curve(l, k, p);
  EXPECT_EQ(test::distance_to_path(l, k, p), 0.0);
  const Vec3 n = (b - a).cross(p - a).normalized();
  for (const SurfacePoint& q : l.curve(k).path) EXPECT_LT(std::abs((q.position(m) - a).dot(n)), 0.02 * test::longest_edge(m));
  expect_only_curve_changed(before, l, k);
  test::expect_valid_cover(l);
}

TEST(RerouteCurve, refusals) {
  PatchLayout l = test::four_quads(8);
  // A boundary curve, a point at the curve's end.
  std::size_t boundary = 0;
  while (!l.curves()[boundary].on_mesh_boundary()) ++boundary;
  test::expect_refused(l, [&](PatchLayout& x) { reroute_curve(x, CurveId(boundary), Vec3(0.3, 0.3, 0)); }, "mesh boundary");
  CurveId k;  // centre to (1/2, 0): between patches SW and SE
  for (std::size_t i = 0; i < l.curves().size(); ++i)
    if ((l.curves()[i].start == CornerId(8) && l.curves()[i].end == CornerId(1)) || (l.curves()[i].start == CornerId(1) && l.curves()[i].end == CornerId(8)))
      k = CurveId(i);
  test::expect_refused(l, [&](PatchLayout& x) { reroute_curve(x, k, Vec3(0.5, 0.49, 0)); }, "is an end of curve");
  EXPECT_THROW(reroute_curve(l, CurveId(77), Vec3(0.5, 0.5, 0)), InvalidInputError);
}

TEST(RerouteCurve, a_point_outside_its_patches_goes_to_their_nearest_vertex) {
  // Given the curve from the centre to (1/2, 0) between patches SW and SE; when it is to pass
  // through (1/4, 3/4), in neither, then it passes through their vertex nearest that point.
  PatchLayout l = test::four_quads(8);
  CurveId k;
  for (std::size_t i = 0; i < l.curves().size(); ++i)
    if ((l.curves()[i].start == CornerId(8) && l.curves()[i].end == CornerId(1)) || (l.curves()[i].start == CornerId(1) && l.curves()[i].end == CornerId(8)))
      k = CurveId(i);
  const CurveReroute r = reroute_curve(l, k, Vec3(0.25, 0.75, 0));
  EXPECT_FALSE(r.exact);
  EXPECT_NE(r.why_not_exact.find("cannot leave its two patches"), std::string::npos) << r.why_not_exact;
  ASSERT_TRUE(r.through.is_vertex());
  EXPECT_EQ(r.through.vertex, grid_vertex(8, 2, 3)) << "the vertex of SW and SE nearest (1/4, 3/4), off every other curve";
  const auto& path = l.curve(k).path;
  EXPECT_TRUE(std::any_of(path.begin(), path.end(), [&](const SurfacePoint& q) { return q.is_vertex() && q.vertex == r.through.vertex; }));
  test::expect_valid_cover(l);
}


TEST(ReplaceSegment, through_via_points) {
  // The anti-diagonal of two_triangles (curve 0, from (1, 0) to (0, 1)), its middle part replaced by
  // a detour through two points.
  PatchLayout l = test::two_triangles(8);
  const PatchLayout before = l;
  const SurfaceMesh& m = l.base();
  const CurveId k(0);
  const std::vector<Vec3> via = {Vec3(0.375, 0.375, 0), Vec3(0.25, 0.5, 0)};
  replace_segment(l, k, Vec3(0.75, 0.25, 0), Vec3(0.125, 0.875, 0), via);
  for (const Vec3& v : via) EXPECT_EQ(test::distance_to_path(l, k, v), 0.0);
  // The parts outside the segment are kept: the curve still starts and ends as before, near the ends of the segment.
  EXPECT_EQ(l.curve(k).path.front().vertex, before.curve(k).path.front().vertex);
  EXPECT_EQ(l.curve(k).path.back().vertex, before.curve(k).path.back().vertex);
  EXPECT_LT(test::distance_to_path(l, k, Vec3(0.875, 0.125, 0)), 1e-12);
  expect_only_curve_changed(before, l, k);
  test::expect_valid_cover(l);
  (void)m;
}

TEST(ReplaceSegment, without_via_points_reconnects_the_ends) {
  PatchLayout l = test::four_quads(8);
  // Detour the centre-to-(1/2, 0) curve first, then connect the detour's ends directly again.
  CurveId k;
  for (std::size_t i = 0; i < l.curves().size(); ++i)
    if ((l.curves()[i].start == CornerId(8) && l.curves()[i].end == CornerId(1)) || (l.curves()[i].start == CornerId(1) && l.curves()[i].end == CornerId(8)))
      k = CurveId(i);
  replace_segment(l, k, Vec3(0.5, 0.125, 0), Vec3(0.5, 0.375, 0), {Vec3(0.375, 0.25, 0)});
  EXPECT_EQ(test::distance_to_path(l, k, Vec3(0.375, 0.25, 0)), 0.0);
  test::expect_valid_cover(l);
  replace_segment(l, k, Vec3(0.5, 0.125, 0), Vec3(0.5, 0.375, 0));
  for (const SurfacePoint& p : l.curve(k).path) EXPECT_NEAR(p.position(l.base()).x(), 0.5, 1e-12);
  test::expect_valid_cover(l);
}

TEST(ReplaceSegment, refusals) {
  PatchLayout l = test::two_triangles(8);
  // Through a corner of the layout; crossing itself; on the boundary; the same point twice.
  test::expect_refused(l, [](PatchLayout& x) { replace_segment(x, CurveId(0), Vec3(0.75, 0.25, 0), Vec3(0.25, 0.75, 0), {Vec3(0, 0, 0)}); },
                       "passes through corner 0");
  test::expect_refused(l, [](PatchLayout& x) {
    replace_segment(x, CurveId(0), Vec3(0.75, 0.25, 0), Vec3(0.25, 0.75, 0), {Vec3(0.125, 0.875, 0), Vec3(0.875, 0.125, 0)});
  }, "not simple");
  test::expect_refused(l, [](PatchLayout& x) { replace_segment(x, CurveId(1), Vec3(0.25, 0, 0), Vec3(0.75, 0, 0)); }, "mesh boundary");
  EXPECT_THROW(replace_segment(l, CurveId(0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0.5, 0)), InvalidInputError);
  test::expect_same_layout(l, test::two_triangles(8));
}

}  // namespace
}  // namespace meshfit

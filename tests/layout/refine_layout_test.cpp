#include "meshfit/layout/refine_layout.h"

#include <gtest/gtest.h>

#include "layout/layout_test_util.h"
#include "meshfit/layout/quadrangulate.h"
#include "meshfit/mesh/shapes.h"

namespace meshfit {
namespace {

//! The unit square as two faces; in face 0 (a, b, c), rotated so that b->c is the interior edge,
//! corners at the middles A, B, C of its three edges: a quad a-A-B-C and two triangles A-b-B and
//! B-c-C in face 0, the quad c-B-b-q in face 1. Curves A->B and B->C each cross face 0 in one segment.
struct CoarseLayout {
  PatchLayout layout;
  CurveId ab, bc;
};

CoarseLayout coarse_layout() {
  const auto mesh = test::make_mesh(shapes::plane_grid(1, 1));
  const SurfaceMesh& m = *mesh;
  Halfedge h0 = m.halfedge(Face(0), 0);
  while (m.is_boundary(m.next(h0)) || !m.is_boundary(h0)) h0 = m.next(h0);
  const Halfedge h1 = m.next(h0), h2 = m.next(h1);
  const Vertex a = m.from_vertex(h0), b = m.from_vertex(h1), c = m.from_vertex(h2);
  const Vertex q = m.from_vertex(m.prev(m.opposite(h1)));
  PatchLayout l(mesh);
  const SurfacePoint pa = SurfacePoint::at_vertex(a), pb = SurfacePoint::at_vertex(b), pc = SurfacePoint::at_vertex(c),
                     pq = SurfacePoint::at_vertex(q);
  const SurfacePoint A = SurfacePoint::on_edge(h0, 0.5), B = SurfacePoint::on_edge(h1, 0.5), C = SurfacePoint::on_edge(h2, 0.5);
  const CornerId ca = l.add_corner(pa), cb = l.add_corner(pb), cc = l.add_corner(pc), cq = l.add_corner(pq);
  const CornerId cA = l.add_corner(A), cB = l.add_corner(B), cC = l.add_corner(C);
  const CurveId aA = l.add_curve(ca, cA, {pa, A}), AB = l.add_curve(cA, cB, {A, B}), BC = l.add_curve(cB, cC, {B, C}),
                Ca = l.add_curve(cC, ca, {C, pa}), Ab = l.add_curve(cA, cb, {A, pb}), bB = l.add_curve(cb, cB, {pb, B}),
                Bc = l.add_curve(cB, cc, {B, pc}), cC_ = l.add_curve(cc, cC, {pc, C}), bq = l.add_curve(cb, cq, {pb, pq}),
                qc = l.add_curve(cq, cc, {pq, pc});
  l.add_patch({{aA, true}, {AB, true}, {BC, true}, {Ca, true}});
  l.add_patch({{Ab, true}, {bB, true}, {AB, false}});
  l.add_patch({{Bc, true}, {cC_, true}, {BC, false}});
  l.add_patch({{Bc, false}, {bB, false}, {bq, true}, {qc, true}});
  l.update_wings();
  return {std::move(l), AB, BC};
}

TEST(RefineLayout, curves_crossing_a_single_face_are_found) {
  const CoarseLayout c = coarse_layout();
  ASSERT_TRUE(validate_layout(c.layout).empty()) << test::list_violations(validate_layout(c.layout));
  EXPECT_EQ(curves_crossing_single_face(c.layout), (std::vector<CurveId>{c.ab, c.bc}));
  // Curves along edges or with more than one segment are not.
  EXPECT_TRUE(curves_crossing_single_face(test::four_quads(8)).empty());
  EXPECT_TRUE(curves_crossing_single_face(test::two_triangles(8)).empty());
}

TEST(RefineLayout, the_refined_layout_is_the_same_layout_on_a_finer_mesh) {
  const CoarseLayout c = coarse_layout();
  const PatchLayout fine = refine_layout_mesh(c.layout, std::vector<CurveId>{c.ab, c.bc});
  test::expect_valid_cover(fine);
  const SurfaceMesh &old_mesh = c.layout.base(), &new_mesh = fine.base();
  EXPECT_GT(new_mesh.n_faces(), old_mesh.n_faces());
  for (std::size_t v = 0; v < old_mesh.n_vertices(); ++v) EXPECT_EQ(new_mesh.position(Vertex(v)), old_mesh.position(Vertex(v)));
  ASSERT_EQ(fine.patches().size(), c.layout.patches().size());
  for (std::size_t p = 0; p < fine.patches().size(); ++p) EXPECT_EQ(fine.patches()[p].sides, c.layout.patches()[p].sides);
  for (std::size_t k = 0; k < fine.curves().size(); ++k) {
    const Curve &a = c.layout.curves()[k], &b = fine.curves()[k];
    EXPECT_EQ(a.start, b.start);
    EXPECT_EQ(a.end, b.end);
    // The same geometric curve: the same end points, now mesh vertices.
    EXPECT_EQ((a.path.front().position(old_mesh) - b.path.front().position(new_mesh)).norm(), 0.0);
    EXPECT_EQ((a.path.back().position(old_mesh) - b.path.back().position(new_mesh)).norm(), 0.0);
    for (const SurfacePoint& s : b.path) EXPECT_TRUE(s.is_vertex());
  }
  EXPECT_TRUE(curves_crossing_single_face(fine).empty());
}

TEST(RefineLayout, subdivision_refines_where_a_curve_crosses_a_single_face) {
  CoarseLayout c = coarse_layout();
  const QuadrangulateReport r = subdivide_layout(c.layout);
  // Two quads into four each, two triangles into three each.
  EXPECT_EQ(r.quads_split_four, 2u);
  EXPECT_EQ(r.triangles_split, 2u);
  EXPECT_EQ(c.layout.n_alive_patches(), 14u);
  for (const Patch& p : c.layout.patches()) {
    if (p.alive) {
      EXPECT_TRUE(p.is_quad());
    }
  }
  test::expect_valid_cover(c.layout);
  // Once more: the patches at b and c are now too coarse for centre corners, so the mesh is refined
  // along every curve first.
  subdivide_layout(c.layout);
  EXPECT_EQ(c.layout.n_alive_patches(), 56u);
  test::expect_valid_cover(c.layout);
}

}  // namespace
}  // namespace meshfit

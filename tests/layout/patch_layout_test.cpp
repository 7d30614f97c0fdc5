#include "meshfit/layout/patch_layout.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "layout/layout_test_util.h"
#include "meshfit/core/error.h"

namespace meshfit {
namespace {

using test::four_quads;
using test::octahedron;
using test::two_triangles;

Halfedge find_halfedge(const SurfaceMesh& m, Vertex u, Vertex v) {
  Halfedge found;
  m.for_each_outgoing(u, [&](Halfedge h) {
    if (m.to_vertex(h) == v) found = h;
  });
  return found;
}

std::vector<double> patch_areas(const PatchLayout& layout, const CutLayout& cut) {
  std::vector<double> area(layout.patches().size(), 0);
  for (std::size_t f = 0; f < cut.mesh.n_faces(); ++f) area[cut.face_patch[f].index()] += cut.mesh.face_area(Face(f));
  return area;
}

// Every face has one live patch, and the faces beside each curve are in its left and right patches.
void expect_consistent_cut(const PatchLayout& layout, const CutLayout& cut) {
  ASSERT_EQ(cut.face_patch.size(), cut.mesh.n_faces());
  ASSERT_EQ(cut.face_origin.size(), cut.mesh.n_faces());
  ASSERT_EQ(cut.curve_vertices.size(), layout.curves().size());
  for (std::size_t f = 0; f < cut.mesh.n_faces(); ++f) {
    ASSERT_TRUE(cut.face_patch[f].valid()) << "face " << f;
    EXPECT_TRUE(layout.patch(cut.face_patch[f]).alive) << "face " << f;
  }
  for (std::size_t k = 0; k < layout.curves().size(); ++k) {
    const Curve& c = layout.curves()[k];
    const auto& chain = cut.curve_vertices[k];
    if (!c.alive) {
      EXPECT_TRUE(chain.empty());
      continue;
    }
    ASSERT_GE(chain.size(), 2u) << "curve " << k;
    EXPECT_EQ(chain.front(), layout.corner(c.start).point.vertex);
    EXPECT_EQ(chain.back(), layout.corner(c.end).point.vertex);
    for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
      const Halfedge uv = find_halfedge(cut.mesh, chain[i], chain[i + 1]), vu = find_halfedge(cut.mesh, chain[i + 1], chain[i]);
      ASSERT_TRUE(uv.valid()) << "curve " << k << " has no face on its left at " << i;
      EXPECT_EQ(cut.face_patch[cut.mesh.face(uv).index()], c.left) << "curve " << k;
      EXPECT_EQ(vu.valid(), !c.on_mesh_boundary()) << "curve " << k;
      if (vu.valid()) {
        EXPECT_EQ(cut.face_patch[cut.mesh.face(vu).index()], c.right) << "curve " << k;
      }
    }
  }
}

}  // namespace

TEST(PatchLayout, add_patch_records_the_patch_on_the_side_it_walks) {
  const PatchLayout l = four_quads();
  for (std::size_t p = 0; p < l.patches().size(); ++p)
    for (const PatchSide& s : l.patches()[p].sides)
      EXPECT_EQ(s.forward ? l.curve(s.curve).left : l.curve(s.curve).right, PatchId(p)) << "patch " << p;
  // Interior curves get two patches, boundary curves one.
  std::size_t boundary = 0;
  for (const Curve& c : l.curves()) {
    EXPECT_TRUE(c.left.valid());
    EXPECT_NE(c.left, c.right);
    boundary += c.on_mesh_boundary();
  }
  EXPECT_EQ(boundary, 8u);  // two per side of the square
}

TEST(PatchLayout, update_wings_follows_the_counter_clockwise_sides) {
  const PatchLayout l = four_quads();
  for (std::size_t p = 0; p < l.patches().size(); ++p) {
    const auto& sides = l.patches()[p].sides;
    const std::size_t n = sides.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Curve& c = l.curve(sides[i].curve);
      EXPECT_EQ(sides[i].forward ? c.left_prev : c.right_prev, sides[(i + n - 1) % n].curve) << "patch " << p << " side " << i;
      EXPECT_EQ(sides[i].forward ? c.left_next : c.right_next, sides[(i + 1) % n].curve) << "patch " << p << " side " << i;
      // Consecutive sides meet.
      EXPECT_EQ(l.side_end(sides[i]), l.side_start(sides[(i + 1) % n]));
    }
  }
  for (const Curve& c : l.curves())
    if (c.on_mesh_boundary()) {
      EXPECT_FALSE(c.right_prev.valid() || c.right_next.valid());
    }
}

TEST(PatchLayout, update_wings_clears_pointers_of_removed_patches) {
  PatchLayout l = four_quads();
  const PatchSide side = l.patches()[2].sides[0];
  test::tamper(l, [](LayoutTables& t) { t.patches[2].alive = false; });
  l.update_wings();
  const Curve& c = l.curve(side.curve);
  EXPECT_FALSE((side.forward ? c.left_prev : c.right_prev).valid());
  EXPECT_FALSE((side.forward ? c.left_next : c.right_next).valid());
}

TEST(PatchLayout, counts_only_live_elements_and_ids_stay_put) {
  PatchLayout l = four_quads();
  const std::size_t corners = l.n_alive_corners(), curves = l.n_alive_curves(), patches = l.n_alive_patches();
  EXPECT_EQ(corners, l.corners().size());
  test::tamper(l, [](LayoutTables& t) {
    t.corners[3].alive = false;
    t.curves[5].alive = false;
    t.patches[1].alive = false;
  });
  EXPECT_EQ(l.n_alive_corners(), corners - 1);
  EXPECT_EQ(l.n_alive_curves(), curves - 1);
  EXPECT_EQ(l.n_alive_patches(), patches - 1);
  // A new element gets a new id; the dead one keeps its slot.
  const CornerId c = l.add_corner(Vertex(7));
  EXPECT_EQ(c.index(), corners);
  EXPECT_FALSE(l.corners()[3].alive);
}

TEST(PatchLayoutCut, four_quads_split_the_square_in_equal_quarters) {
  // Given the grid cut by the two middle lines, when it is cut
  const PatchLayout l = four_quads(8);
  const CutLayout cut = l.cut();
  // then every face is in one patch, beside each curve are its patches,
  expect_consistent_cut(l, cut);
  // the curves run along edges, so nothing is split, and each quad has a quarter of the faces and area.
  EXPECT_EQ(cut.mesh.n_faces(), l.base().n_faces());
  std::vector<std::size_t> count(4, 0);
  for (PatchId p : cut.face_patch) ++count[p.index()];
  for (std::size_t p = 0; p < 4; ++p) EXPECT_EQ(4 * count[p], cut.mesh.n_faces()) << "patch " << p;
  for (double a : patch_areas(l, cut)) EXPECT_NEAR(a, 0.25, 1e-12);
  // SW patch 0 is the quarter at the origin.
  for (std::size_t f = 0; f < cut.mesh.n_faces(); ++f) {
    const Vec3 c = cut.mesh.centroid(Face(f));
    EXPECT_EQ(cut.face_patch[f].index(), (c.y() > 0.5 ? 2u : 0u) + ((c.x() > 0.5) != (c.y() > 0.5) ? 1u : 0u));
  }
}

TEST(PatchLayoutCut, two_triangles_split_the_square_along_the_walked_diagonal) {
  const PatchLayout l = two_triangles(8);
  const CutLayout cut = l.cut();
  expect_consistent_cut(l, cut);
  EXPECT_GT(cut.mesh.n_vertices(), l.base().n_vertices());  // the walk crossed edges
  for (double a : patch_areas(l, cut)) EXPECT_NEAR(a, 0.5, 1e-12);
  for (std::size_t f = 0; f < cut.mesh.n_faces(); ++f) {
    const Vec3 c = cut.mesh.centroid(Face(f));
    EXPECT_EQ(cut.face_patch[f], PatchId(c.x() + c.y() < 1 ? 0 : 1)) << "face " << f;
  }
}

TEST(PatchLayoutCut, octahedral_layout_covers_the_sphere) {
  const PatchLayout l = octahedron(3);
  const CutLayout cut = l.cut();
  expect_consistent_cut(l, cut);
  const auto area = patch_areas(l, cut);
  double total = 0;
  for (double a : area) total += a;
  EXPECT_NEAR(total, test::mesh_area(l.base()), 1e-12 * total);
  for (double a : area) EXPECT_NEAR(a, total / 8, 0.1 * total / 8);
  // The patch graph has the sphere's Euler characteristic.
  const auto chi = static_cast<long>(l.n_alive_corners()) - static_cast<long>(l.n_alive_curves()) + static_cast<long>(l.n_alive_patches());
  EXPECT_EQ(chi, 2);
  // Each face's patch is the octant of its centroid.
  std::size_t wrong_octant = 0;
  for (std::size_t f = 0; f < cut.mesh.n_faces(); ++f) {
    const Vec3 c = cut.mesh.centroid(Face(f));
    const std::size_t octant = 4u * (c.x() < 0) + 2u * (c.y() < 0) + (c.z() < 0);
    wrong_octant += cut.face_patch[f].index() != octant;
  }
  EXPECT_LT(wrong_octant, cut.mesh.n_faces() / 20);  // the corners are only near the axes
}

TEST(PatchLayoutCut, faces_of_a_missing_patch_are_refused) {
  PatchLayout l = four_quads();
  l.remove_patch(PatchId(2));
  try {
    (void)l.cut();
    FAIL() << "no error";
  } catch (const TopologyError& e) {
    EXPECT_NE(std::string(e.what()).find("in no patch"), std::string::npos) << e.what();
  }
}

TEST(PatchLayoutCut, a_curve_naming_the_wrong_patch_is_refused) {
  // The curve between SW and SE claims SE on its left: the faces there get two patches.
  PatchLayout l = four_quads();
  const CurveId k = l.patches()[0].sides[1].curve;  // SW's side from the bottom middle to the centre
  test::tamper(l, [&](LayoutTables& t) { t.curves[k.index()].left = PatchId(1); });
  try {
    (void)l.cut();
    FAIL() << "no error";
  } catch (const TopologyError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("patch 0"), std::string::npos) << m;
    EXPECT_NE(m.find("patch 1"), std::string::npos) << m;
  }
}

TEST(PatchLayoutCut, a_broken_path_is_a_topology_error) {
  PatchLayout l = four_quads();
  std::vector<SurfacePoint> path = l.curve(CurveId(0)).path;
  path.erase(path.begin() + 1);  // two points two edges apart share no face
  path.erase(path.begin() + 1);
  l.set_path(CurveId(0), path);
  EXPECT_THROW((void)l.cut(), TopologyError);
  path[1] = SurfacePoint::at_vertex(Vertex(1 << 20));
  l.set_path(CurveId(0), path);
  EXPECT_THROW((void)l.cut(), TopologyError);
}

// --- the mutators keep the winged-edge invariants

namespace {

// left/right name the live patch that walks each side, and the wings are what update_wings derives.
void expect_linked(const PatchLayout& l) {
  PatchLayout relinked = l;
  relinked.update_wings();
  for (std::size_t k = 0; k < l.curves().size(); ++k) {
    const Curve &c = l.curves()[k], &d = relinked.curves()[k];
    if (!c.alive) continue;
    EXPECT_EQ(c.left_prev, d.left_prev) << "curve " << k;
    EXPECT_EQ(c.left_next, d.left_next) << "curve " << k;
    EXPECT_EQ(c.right_prev, d.right_prev) << "curve " << k;
    EXPECT_EQ(c.right_next, d.right_next) << "curve " << k;
    for (const PatchId p : {c.left, c.right}) {
      if (p.valid()) {
        EXPECT_TRUE(l.patch(p).alive) << "curve " << k << " names dead patch " << p.value();
      }
    }
  }
  for (std::size_t p = 0; p < l.patches().size(); ++p) {
    if (!l.patches()[p].alive) continue;
    for (const PatchSide& s : l.patches()[p].sides)
      EXPECT_EQ(s.forward ? l.curve(s.curve).left : l.curve(s.curve).right, PatchId(p)) << "patch " << p;
  }
}

// `change` is refused with an InternalError naming `what`, and `l` is left as it was.
template <class Change>
void expect_refused(PatchLayout& l, Change&& change, const std::string& what) {
  const PatchLayout before = l;
  try {
    change(l);
    ADD_FAILURE() << "not refused: " << what;
  } catch (const InternalError& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
  test::expect_same_layout(l, before);
}

}  // namespace

TEST(PatchLayoutMutators, split_curve_gives_both_patches_the_two_parts) {
  // Given the SW/SE curve from the bottom middle to the centre, split at its middle point
  PatchLayout l = four_quads(8);
  const CurveId k = l.patches()[0].sides[1].curve;
  const Curve old = l.curve(k);
  const CurveSplit split = l.split_curve(k, old.path.size() / 2);
  // then k ends at the new corner and the new curve goes on to k's old end, on the same patches,
  EXPECT_EQ(l.curve(k).end, split.corner);
  EXPECT_EQ(l.curve(split.second).start, split.corner);
  EXPECT_EQ(l.curve(split.second).end, old.end);
  EXPECT_EQ(l.curve(split.second).left, old.left);
  EXPECT_EQ(l.curve(split.second).right, old.right);
  EXPECT_TRUE(same_point(l.base(), l.curve(k).path.back(), l.corner(split.corner).point));
  EXPECT_TRUE(same_point(l.base(), l.curve(split.second).path.front(), l.corner(split.corner).point));
  // each of them has five sides that still meet, and the pointers follow.
  for (const PatchId p : {old.left, old.right}) {
    const auto& sides = l.patch(p).sides;
    ASSERT_EQ(sides.size(), 5u);
    for (std::size_t i = 0; i < sides.size(); ++i) EXPECT_EQ(l.side_end(sides[i]), l.side_start(sides[(i + 1) % sides.size()]));
  }
  expect_linked(l);
}

TEST(PatchLayoutMutators, set_sides_and_remove_patch_relink_the_curves) {
  // Given two triangles, when the lower one is removed
  PatchLayout l = two_triangles(8);
  const std::vector<PatchSide> lower = l.patch(PatchId(0)).sides;
  l.remove_patch(PatchId(0));
  // then its curves lose it, and the diagonal keeps only the upper triangle
  for (const PatchSide& s : lower) EXPECT_FALSE((s.forward ? l.curve(s.curve).left : l.curve(s.curve).right).valid());
  EXPECT_EQ(l.curve(CurveId(0)).right, PatchId(1));
  expect_linked(l);
  // and the upper one can take the diagonal's free side (here: its rotated own sides again).
  std::vector<PatchSide> upper = l.patch(PatchId(1)).sides;
  std::rotate(upper.begin(), upper.begin() + 1, upper.end());
  l.set_sides(PatchId(1), upper);
  EXPECT_EQ(l.patch(PatchId(1)).sides, upper);
  expect_linked(l);
}

TEST(PatchLayoutMutators, sides_that_do_not_close_are_refused) {
  PatchLayout l = four_quads();
  std::vector<PatchSide> sides = l.patch(PatchId(0)).sides;
  std::swap(sides[1], sides[2]);
  expect_refused(l, [&](PatchLayout& x) { x.set_sides(PatchId(0), sides); }, "ends at corner");
  sides.pop_back();
  expect_refused(l, [&](PatchLayout& x) { x.set_sides(PatchId(0), {sides.begin(), sides.begin() + 2}); }, "ends at corner");
  expect_refused(l, [&](PatchLayout& x) { x.add_patch({}); }, "needs sides");
}

TEST(PatchLayoutMutators, a_side_another_patch_walks_is_refused) {
  // SW's sides walked the other way round are its neighbours' sides.
  PatchLayout l = four_quads();
  std::vector<PatchSide> sides = l.patch(PatchId(0)).sides;
  std::reverse(sides.begin(), sides.end());
  for (PatchSide& s : sides) s.forward = !s.forward;
  expect_refused(l, [&](PatchLayout& x) { x.set_sides(PatchId(0), sides); }, "already");
  expect_refused(l, [&](PatchLayout& x) { x.add_patch(l.patch(PatchId(2)).sides); }, "already");
}

TEST(PatchLayoutMutators, removing_what_is_still_used_is_refused) {
  PatchLayout l = four_quads();
  const CurveId k = l.patch(PatchId(0)).sides[0].curve;
  expect_refused(l, [&](PatchLayout& x) { x.remove_curve(k); }, "is a side of live patch 0");
  expect_refused(l, [&](PatchLayout& x) { x.remove_corner(l.curve(k).start); }, "is an end of live curve");
  // Once the patches beside it are gone, the curve and then its corner may go.
  l.remove_patch(l.curve(k).left);
  if (l.curve(k).right.valid()) l.remove_patch(l.curve(k).right);
  l.remove_curve(k);
  EXPECT_FALSE(l.curve(k).alive);
  expect_linked(l);
}

TEST(PatchLayoutMutators, dead_or_unknown_elements_are_refused) {
  PatchLayout l = four_quads();
  l.remove_patch(PatchId(3));
  expect_refused(l, [](PatchLayout& x) { x.set_sides(PatchId(3), x.patch(PatchId(0)).sides); }, "patch 3 is not a live patch");
  expect_refused(l, [](PatchLayout& x) { x.remove_patch(PatchId(3)); }, "patch 3 is not a live patch");
  expect_refused(l, [](PatchLayout& x) { x.set_path(CurveId(40), {}); }, "curve 40 is not a live curve");
  expect_refused(l, [](PatchLayout& x) { x.add_curve(CornerId(0), CornerId(40), {}); }, "corner 40 is not a live corner");
  expect_refused(l, [](PatchLayout& x) { x.add_patch({{CurveId(40), true}}); }, "names curve 40");
  expect_refused(l, [](PatchLayout& x) { x.split_curve(CurveId(0), 0); }, "is not inside curve 0");
}

}  // namespace meshfit

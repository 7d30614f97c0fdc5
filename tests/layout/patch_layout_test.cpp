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
  std::vector<double> area(layout.patches.size(), 0);
  for (std::size_t f = 0; f < cut.mesh.n_faces(); ++f) area[cut.face_patch[f].index()] += cut.mesh.face_area(Face(f));
  return area;
}

// Every face has one live patch, and the faces beside each curve are in its left and right patches.
void expect_consistent_cut(const PatchLayout& layout, const CutLayout& cut) {
  ASSERT_EQ(cut.face_patch.size(), cut.mesh.n_faces());
  ASSERT_EQ(cut.face_origin.size(), cut.mesh.n_faces());
  ASSERT_EQ(cut.curve_vertices.size(), layout.curves.size());
  for (std::size_t f = 0; f < cut.mesh.n_faces(); ++f) {
    ASSERT_TRUE(cut.face_patch[f].valid()) << "face " << f;
    EXPECT_TRUE(layout.patch(cut.face_patch[f]).alive) << "face " << f;
  }
  for (std::size_t k = 0; k < layout.curves.size(); ++k) {
    const Curve& c = layout.curves[k];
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
  for (std::size_t p = 0; p < l.patches.size(); ++p)
    for (const PatchSide& s : l.patches[p].sides)
      EXPECT_EQ(s.forward ? l.curve(s.curve).left : l.curve(s.curve).right, PatchId(p)) << "patch " << p;
  // Interior curves get two patches, boundary curves one.
  std::size_t boundary = 0;
  for (const Curve& c : l.curves) {
    EXPECT_TRUE(c.left.valid());
    EXPECT_NE(c.left, c.right);
    boundary += c.on_mesh_boundary();
  }
  EXPECT_EQ(boundary, 8u);  // two per side of the square
}

TEST(PatchLayout, update_wings_follows_the_counter_clockwise_sides) {
  const PatchLayout l = four_quads();
  for (std::size_t p = 0; p < l.patches.size(); ++p) {
    const auto& sides = l.patches[p].sides;
    const std::size_t n = sides.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Curve& c = l.curve(sides[i].curve);
      EXPECT_EQ(sides[i].forward ? c.left_prev : c.right_prev, sides[(i + n - 1) % n].curve) << "patch " << p << " side " << i;
      EXPECT_EQ(sides[i].forward ? c.left_next : c.right_next, sides[(i + 1) % n].curve) << "patch " << p << " side " << i;
      // Consecutive sides meet.
      EXPECT_EQ(l.side_end(sides[i]), l.side_start(sides[(i + 1) % n]));
    }
  }
  for (const Curve& c : l.curves)
    if (c.on_mesh_boundary()) {
      EXPECT_FALSE(c.right_prev.valid() || c.right_next.valid());
    }
}

TEST(PatchLayout, update_wings_clears_pointers_of_removed_patches) {
  PatchLayout l = four_quads();
  const PatchSide side = l.patches[2].sides[0];
  l.patches[2].alive = false;
  l.update_wings();
  const Curve& c = l.curve(side.curve);
  EXPECT_FALSE((side.forward ? c.left_prev : c.right_prev).valid());
  EXPECT_FALSE((side.forward ? c.left_next : c.right_next).valid());
}

TEST(PatchLayout, counts_only_live_elements_and_ids_stay_put) {
  PatchLayout l = four_quads();
  const std::size_t corners = l.n_alive_corners(), curves = l.n_alive_curves(), patches = l.n_alive_patches();
  EXPECT_EQ(corners, l.corners.size());
  l.corners[3].alive = false;
  l.curves[5].alive = false;
  l.patches[1].alive = false;
  EXPECT_EQ(l.n_alive_corners(), corners - 1);
  EXPECT_EQ(l.n_alive_curves(), curves - 1);
  EXPECT_EQ(l.n_alive_patches(), patches - 1);
  // A new element gets a new id; the dead one keeps its slot.
  const CornerId c = l.add_corner(Vertex(7));
  EXPECT_EQ(c.index(), corners);
  EXPECT_FALSE(l.corners[3].alive);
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
  l.patches[2].alive = false;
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
  const CurveId k = l.patches[0].sides[1].curve;  // SW's side from the bottom middle to the centre
  l.curves[k.index()].left = PatchId(1);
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
  auto& path = l.curves[0].path;
  path.erase(path.begin() + 1);  // two points two edges apart share no face
  path.erase(path.begin() + 1);
  EXPECT_THROW((void)l.cut(), TopologyError);
  l.curves[0].path[1] = SurfacePoint::at_vertex(Vertex(1 << 20));
  EXPECT_THROW((void)l.cut(), TopologyError);
}

}  // namespace meshfit

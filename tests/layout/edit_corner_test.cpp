#include "meshfit/layout/edit_corner.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "edit_test_util.h"
#include "meshfit/layout/detail/edit_routing.h"
#include "meshfit/segmentation/corners.h"

namespace meshfit {
namespace {

using test::grid_vertex;

// Every point of the curve lies on the straight segment between its ends (flat meshes).
void expect_straight(const PatchLayout& l, CurveId k) {
  const SurfaceMesh& m = l.base();
  const Curve& c = l.curve(k);
  const Vec3 a = c.path.front().position(m), b = c.path.back().position(m);
  for (const SurfacePoint& p : c.path) EXPECT_LT((p.position(m) - a).cross(b - a).norm() / (b - a).norm(), 1e-12) << "curve " << k.value();
}

// Every point of the curve lies in the plane through o with normal n, within tol.
void expect_in_plane(const PatchLayout& l, CurveId k, const Vec3& o, const Vec3& n, double tol) {
  for (const SurfacePoint& p : l.curve(k).path) EXPECT_LT(std::abs((p.position(l.base()) - o).dot(n)), tol) << "curve " << k.value();
}

std::vector<CurveId> curves_at(const PatchLayout& l, CornerId c) {
  std::vector<CurveId> out;
  for (std::size_t k = 0; k < l.curves().size(); ++k)
    if (l.curves()[k].alive && (l.curves()[k].start == c || l.curves()[k].end == c)) out.push_back(CurveId(k));
  return out;
}

// Curves not at the corner are untouched.
void expect_others_unchanged(const PatchLayout& before, const PatchLayout& after, CornerId c, bool boundary_curves_may_change) {
  for (std::size_t k = 0; k < before.curves().size(); ++k) {
    const Curve& x = before.curves()[k];
    if (x.start == c || x.end == c) continue;
    if (boundary_curves_may_change && x.on_mesh_boundary()) continue;
    ASSERT_EQ(x.path.size(), after.curves()[k].path.size()) << "curve " << k;
    for (std::size_t i = 0; i < x.path.size(); ++i) EXPECT_TRUE(x.path[i].vertex == after.curves()[k].path[i].vertex);
  }
}

CornerId far_end(const Curve& k, CornerId c) { return k.start == c ? k.end : k.start; }

// The tetrahedral layout of an icosphere: 4 corners of valence 3, curves on planes through the centre.
PatchLayout tetrahedron(int level = 3) {
  test::LayoutBuilder b(test::make_mesh(shapes::icosphere(level)));
  const SurfaceMesh& m = b.layout().base();
  const std::array<Vec3, 4> dirs = {Vec3(1, 1, 1), Vec3(1, -1, -1), Vec3(-1, 1, -1), Vec3(-1, -1, 1)};
  std::array<CornerId, 4> c;
  for (int i = 0; i < 4; ++i) c[i] = b.corner(test::nearest_vertex(m, dirs[i].normalized()));
  const test::Route walk = test::plane_route([](const Vec3&, const Vec3&) { return Vec3::Zero(); });
  for (int skip = 0; skip < 4; ++skip) {
    std::vector<int> t;
    for (int i = 0; i < 4; ++i)
      if (i != skip) t.push_back(i);
    // Counter-clockwise seen from outside: the normal points away from the skipped corner.
    const Vec3 n = (dirs[t[1]] - dirs[t[0]]).cross(dirs[t[2]] - dirs[t[0]]);
    if (n.dot(dirs[t[0]] - dirs[skip]) < 0) std::swap(t[1], t[2]);
    b.patch({c[t[0]], c[t[1]], c[t[2]]}, walk);
  }
  return b.finish();
}

TEST(MoveCorner, even_valence_corner_on_a_flat_grid) {
  // Given the four quads; when the centre corner (valence 4) is dragged to (0.63, 0.37)
  PatchLayout l = test::four_quads(8);
  const PatchLayout before = l;
  const CornerId mid(8);
  ASSERT_EQ(test::corner_vertex(l, mid), grid_vertex(8, 4, 4));
  move_corner(l, mid, Vec3(0.63, 0.37, 0));
  // Then it sits at the nearest grid vertex, its four curves are straight (the paper's plane is the
  // grid's own there, so the normal sections are taken), the rest is untouched, the layout is valid.
  EXPECT_EQ(test::corner_vertex(l, mid), grid_vertex(8, 5, 3));
  for (CurveId k : curves_at(l, mid)) expect_straight(l, k);
  expect_others_unchanged(before, l, mid, false);
  test::expect_valid_cover(l);
}

TEST(MoveCorner, boundary_corner_slides_along_the_boundary) {
  PatchLayout l = test::four_quads(8);
  const PatchLayout before = l;
  const CornerId s(1);  // at (1/2, 0)
  move_corner(l, s, Vec3(0.76, 0.01, 0));
  EXPECT_EQ(test::corner_vertex(l, s), grid_vertex(8, 6, 0));
  for (CurveId k : curves_at(l, s)) {
    const Curve& c = l.curve(k);
    if (c.on_mesh_boundary()) {
      for (const SurfacePoint& p : c.path) EXPECT_TRUE(p.is_vertex() && l.base().is_boundary(p.vertex));
    } else {
      expect_straight(l, k);
    }
  }
  expect_others_unchanged(before, l, s, false);
  test::expect_valid_cover(l);
}

TEST(MoveCorner, even_valence_on_a_sphere_keeps_opposite_curves_in_one_plane) {
  PatchLayout l = test::octahedron(3);
  const SurfaceMesh& m = l.base();
  const CornerId top(4);  // +z
  const Vec3 to = m.position(test::nearest_vertex(m, Vec3(0.25, 0.15, 1).normalized()));
  move_corner(l, top, to);
  const Vec3 a = m.position(test::corner_vertex(l, top));
  EXPECT_EQ(a, to);
  EXPECT_NE(test::corner_vertex(l, top), test::corner_vertex(test::octahedron(3), top));
  // Opposite curves: the ones to +x and -x, and to +y and -y.
  const std::vector<CurveId> at = curves_at(l, top);
  ASSERT_EQ(at.size(), 4u);
  for (int axis = 0; axis < 2; ++axis) {
    const Vec3 b = m.position(test::corner_vertex(l, CornerId(2 * axis))), c = m.position(test::corner_vertex(l, CornerId(2 * axis + 1)));
    const Vec3 n = (b - a).cross(c - a).normalized();
    int in_plane = 0;
    for (CurveId k : at) {
      const CornerId e = far_end(l.curve(k), top);
      if (e != CornerId(2 * axis) && e != CornerId(2 * axis + 1)) continue;
      expect_in_plane(l, k, a, n, 0.02 * test::longest_edge(m));  // up to the cut's snapping
      ++in_plane;
    }
    EXPECT_EQ(in_plane, 2);
  }
  test::expect_valid_cover(l);
}

TEST(MoveCorner, odd_valence_on_a_sphere_follows_the_plane_through_the_projected_midpoint) {
  PatchLayout l = tetrahedron(3);
  const SurfaceMesh& m = l.base();
  const CornerId c(0);
  const Vec3 to = m.position(test::nearest_vertex(m, Vec3(1, 0.7, 1.1).normalized()));
  move_corner(l, c, to);
  const Vec3 a = m.position(test::corner_vertex(l, c));
  EXPECT_EQ(a, to);
  const std::vector<CurveId> at = curves_at(l, c);
  ASSERT_EQ(at.size(), 3u);
  for (CurveId k : at) {
    // The plane through A, B and the point of the mesh closest to the midpoint of A and B.
    const Vec3 b = m.position(test::corner_vertex(l, far_end(l.curve(k), c))), mid = 0.5 * (a + b);
    Vec3 projected = m.position(Vertex(0));
    for (std::size_t f = 0; f < m.n_faces(); ++f) {
      const auto v = m.vertices(Face(f));
      const Vec3 q = closest_point_on_triangle(mid, m.position(v[0]), m.position(v[1]), m.position(v[2]));
      if ((q - mid).norm() < (projected - mid).norm()) projected = q;
    }
    // (Up to the cut's snapping of points within 2% of an edge's end onto it.)
    expect_in_plane(l, k, a, (b - a).cross(projected - a).normalized(), 0.02 * test::longest_edge(m));
  }
  test::expect_valid_cover(l);
}

TEST(MoveCorner, odd_valence_on_a_flat_grid) {
  // Three patches around an interior corner of valence 3.
  test::LayoutBuilder b(test::make_mesh(shapes::plane_grid(8, 8)));
  auto c = [&](int i, int j) { return b.corner(grid_vertex(8, i, j)); };
  const CornerId sw = c(0, 0), s = c(4, 0), se = c(8, 0), ne = c(8, 8), nw = c(0, 8), m = c(4, 4);
  const test::Route r = test::plane_route([](const Vec3& a, const Vec3&) { return Vec3(a + Vec3::UnitZ()); });
  b.patch({s, se, ne, m}, r);
  b.patch({m, ne, nw}, r);
  b.patch({sw, s, m, nw}, r);
  PatchLayout l = b.finish();
  test::expect_valid_cover(l);
  move_corner(l, m, Vec3(0.374, 0.626, 0));
  EXPECT_EQ(test::corner_vertex(l, m), grid_vertex(8, 3, 5));
  for (CurveId k : curves_at(l, m)) expect_straight(l, k);
  test::expect_valid_cover(l);
}

TEST(MoveCorner, lands_at_the_allowed_point_nearest_a_goal_it_cannot_reach) {
  // Given the four quads; when the centre corner is dragged onto the mesh boundary, then it stops
  // at the vertex inside its patches nearest there, (7/8, 1/4), and says why.
  PatchLayout l = test::four_quads(8);
  const CornerMove moved = move_corner(l, CornerId(8), Vec3(1, 0.3, 0));
  EXPECT_EQ(test::corner_vertex(l, CornerId(8)), grid_vertex(8, 7, 2));
  EXPECT_TRUE(moved.landed.is_vertex() && moved.landed.vertex == grid_vertex(8, 7, 2));
  EXPECT_FALSE(moved.exact);
  EXPECT_NE(moved.why_not_exact.find("cannot move onto the mesh boundary"), std::string::npos) << moved.why_not_exact;
  test::expect_valid_cover(l);
  // Given the octahedron; when corner 4 is dragged onto corner 0, then it stops short of it.
  PatchLayout o = test::octahedron(3);
  const Vec3 plus_x = o.base().position(test::corner_vertex(o, CornerId(0)));
  const Vec3 start = o.base().position(test::corner_vertex(o, CornerId(4)));
  const CornerMove onto = move_corner(o, CornerId(4), plus_x);
  EXPECT_FALSE(onto.exact);
  EXPECT_NE(onto.why_not_exact.find("corner 0 is there"), std::string::npos) << onto.why_not_exact;
  const Vec3 landed = onto.landed.position(o.base());
  EXPECT_LT((landed - plus_x).norm(), (start - plus_x).norm() / 2) << "more than half the way";
  test::expect_valid_cover(o);
}

TEST(MoveCorner, a_move_that_cannot_land_is_refused_in_the_users_terms) {
  // Given four quads of one grid square each, the centre corner has no vertex to go to: every
  // other vertex is a corner.
  PatchLayout l = test::four_quads(2);
  test::expect_refused(l, [](PatchLayout& x) { move_corner(x, CornerId(8), Vec3(0.1, 0.1, 0)); },
                       "move_corner: corner 8 cannot move to (0.1, 0.1, 0): corner 0 is there at (0, 0, 0)");
}

TEST(MoveCorner, a_refusal_gives_the_place_it_names) {
  // Given the refusal above: its place is corner 0's point, the one the message names.
  PatchLayout l = test::four_quads(2);
  try {
    move_corner(l, CornerId(8), Vec3(0.1, 0.1, 0));
    FAIL() << "not refused";
  } catch (const EditRefused& e) {
    ASSERT_TRUE(e.place().has_value()) << e.what();
    EXPECT_EQ(*e.place(), Vec3(0, 0, 0));
  }
  // A reason naming no place has none; the cut's face is given by its centroid.
  const auto mesh = test::make_mesh(shapes::plane_grid(2, 2));
  EXPECT_FALSE(detail::user_refusal(*mesh, "move_corner: corner 3 is the end of no curve").place.has_value());
  const auto v = mesh->vertices(Face(0));
  const detail::UserReason cut = detail::user_refusal(*mesh, "move_corner refused, it would break the layout:\n  cut: curves cross inside face 0");
  ASSERT_TRUE(cut.place.has_value());
  EXPECT_LT((*cut.place - (mesh->position(v[0]) + mesh->position(v[1]) + mesh->position(v[2])) / 3).norm(), 1e-15);
}

TEST(CornerMoveRegion, is_where_a_move_goes_as_asked) {
  // Given the four quads' centre corner and the region it may be moved to,
  PatchLayout l = test::four_quads(8);
  const CornerId c(8);
  const CornerMoveRegion region = corner_move_region(l, c);
  EXPECT_FALSE(region.on_boundary);
  const auto in_region = [&](Vertex v) { return std::find(region.vertices.begin(), region.vertices.end(), v) != region.vertices.end(); };
  // (every interior vertex of the grid: its own curves may move, the others are on the boundary),
  EXPECT_EQ(region.vertices.size(), 7u * 7u);
  EXPECT_TRUE(in_region(test::corner_vertex(l, c)));
  EXPECT_TRUE(std::is_sorted(region.vertices.begin(), region.vertices.end(), [](Vertex a, Vertex b) { return a.index() < b.index(); }));
  // when it is moved to each vertex of the grid, then it goes exactly there when the vertex is in
  // the region, and lands in the region otherwise.
  const SurfaceMesh& m = l.base();
  for (std::size_t v = 0; v < m.n_vertices(); ++v) {
    PatchLayout moved = l;
    CornerMove result;
    try {
      result = move_corner(moved, c, m.position(Vertex(v)));
    } catch (const EditRefused& e) {
      ADD_FAILURE() << v << ": " << e.what();
      continue;
    }
    EXPECT_TRUE(in_region(result.landed.vertex)) << v;
    EXPECT_EQ(result.exact, in_region(Vertex(v))) << v << ": " << result.why_not_exact;
  }
}

TEST(CornerMoveRegion, of_a_boundary_corner_is_along_its_boundary_curves) {
  // Given a corner on the boundary between two quads, its region is the boundary vertices
  // between the far ends of its two boundary curves (the corner's own place included).
  PatchLayout l = test::four_quads(8);
  const SurfaceMesh& m = l.base();
  std::size_t boundary_corners = 0;
  for (std::size_t c = 0; c < l.corners().size(); ++c) {
    const Vertex at = test::corner_vertex(l, CornerId(c));
    if (!m.is_boundary(at) || curves_at(l, CornerId(c)).size() != 3) continue;
    ++boundary_corners;
    const CornerMoveRegion region = corner_move_region(l, CornerId(c));
    EXPECT_TRUE(region.on_boundary);
    EXPECT_EQ(region.vertices.size(), 7u) << c;
    for (const Vertex v : region.vertices) EXPECT_TRUE(m.is_boundary(v)) << c;
    EXPECT_NE(std::find(region.vertices.begin(), region.vertices.end(), at), region.vertices.end());
  }
  EXPECT_EQ(boundary_corners, 4u);  // the middles of the four sides
  EXPECT_THROW(corner_move_region(l, CornerId(99)), InvalidInputError);
}

TEST(MoveCorner, replays_to_the_same_layout) {
  // The landing depends only on the layout and the request: moving twice from the same layout gives
  // the same layout, as `meshfit edit` replaying the recorded request does.
  PatchLayout a = test::octahedron(3), b = a;
  const Vec3 to = a.base().position(test::corner_vertex(a, CornerId(0)));
  move_corner(a, CornerId(4), to);
  move_corner(b, CornerId(4), to);
  test::expect_same_layout(a, b);
}

TEST(RoutingRefusals, internal_reasons_are_said_in_the_users_terms) {
  const auto mesh = test::make_mesh(shapes::plane_grid(2, 2));
  const SurfaceMesh& m = *mesh;
  const std::string cut = detail::user_reason(m, "move_corner refused, it would break the layout:\n  cut: curves cross inside face 0");
  EXPECT_EQ(cut.rfind("two curves would cross at (", 0), 0u) << cut;
  const std::string plane = detail::user_reason(
      m, "move_corner: curve 3: no plane reaches (1, 0, 0) from (0, 0, 0) inside the patches it may use (the normal section ...: left)");
  EXPECT_EQ(plane, "its curves cannot be drawn inside its patches (none reaches (1, 0, 0))");
  EXPECT_EQ(detail::user_reason(m, "move_corner refused, it would break the layout:\n  curves 1 and 2 meet at (0.5, 0.5, 0), away from a shared corner"),
            "two curves would cross at (0.5, 0.5, 0)");
}

TEST(MoveCorner, bad_arguments_are_invalid_input) {
  PatchLayout l = test::four_quads(8);
  EXPECT_THROW(move_corner(l, CornerId(99), Vec3(0.5, 0.5, 0)), InvalidInputError);
  EXPECT_THROW(move_corner(l, CornerId(8), Vec3(0.5, 0.5, 0.5)), InvalidInputError);  // off the mesh
  test::expect_same_layout(l, test::four_quads(8));
}

}  // namespace
}  // namespace meshfit

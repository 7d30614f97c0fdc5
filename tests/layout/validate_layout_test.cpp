#include "meshfit/layout/patch_layout.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "layout/layout_test_util.h"
#include "meshfit/core/error.h"

namespace meshfit {
namespace {

using test::four_quads;
using test::grid_line;
using test::grid_vertex;
using test::has_violation;
using test::list_violations;
using test::octahedron;
using test::two_triangles;

#define EXPECT_VIOLATION(violations, ...) \
  EXPECT_TRUE(has_violation(violations, {__VA_ARGS__})) << "violations:" << list_violations(violations)

std::string id(std::size_t i) { return std::to_string(i); }

// Records `sides` as patch p's sides and fixes left/right of its curves as set_sides would, but
// without its checks (the sides may be ones set_sides refuses).
void replace_sides(PatchLayout& l, std::size_t p, std::vector<PatchSide> sides) {
  test::tamper(l, [&](LayoutTables& t) {
    for (const PatchSide& s : t.patches[p].sides) {
      Curve& c = t.curves[s.curve.index()];
      (s.forward ? c.left : c.right) = PatchId();
    }
    for (const PatchSide& s : sides) {
      Curve& c = t.curves[s.curve.index()];
      (s.forward ? c.left : c.right) = PatchId(p);
    }
    t.patches[p].sides = std::move(sides);
  });
  l.update_wings();
}

}  // namespace

// --- valid layouts

TEST(ValidateLayout, four_quads_on_a_grid_are_valid) {
  const PatchLayout l = four_quads();
  const auto v = validate_layout(l);
  EXPECT_TRUE(v.empty()) << list_violations(v);
  EXPECT_NO_THROW(validate_layout_or_throw(l));
}

TEST(ValidateLayout, two_triangles_with_a_walked_curve_are_valid) {
  const auto v = validate_layout(two_triangles());
  EXPECT_TRUE(v.empty()) << list_violations(v);
}

TEST(ValidateLayout, octahedral_layout_of_a_sphere_is_valid) {
  for (int level : {2, 3}) {
    const auto v = validate_layout(octahedron(level));
    EXPECT_TRUE(v.empty()) << "level " << level << list_violations(v);
  }
}

TEST(ValidateLayout, a_given_cut_is_checked_too) {
  const PatchLayout l = two_triangles();
  CutLayout cut = l.cut();
  EXPECT_TRUE(validate_layout(l, &cut).empty());
  // A face handed to the other patch is caught.
  cut.face_patch[0] = PatchId(cut.face_patch[0] == PatchId(0) ? 1 : 0);
  const auto v = validate_layout(l, &cut);
  EXPECT_VIOLATION(v, "wrong patch", "face 0");
}

TEST(ValidateLayout, corners_may_lie_inside_edges) {
  for (bool flip : {false, true}) {
    // Given two quads meeting at a corner inside an edge (one curve naming it on the other halfedge)
    const PatchLayout l = test::two_quads_at_an_edge_point(8, flip);
    ASSERT_FALSE(l.corners()[4].point.is_vertex());
    // it is valid, and the cut gives both curves the same end vertex there
    const auto v = validate_layout(l);
    EXPECT_TRUE(v.empty()) << list_violations(v);
    const CutLayout cut = l.cut();
    EXPECT_EQ(cut.curve_vertices[0].back(), cut.curve_vertices[5].front());
    EXPECT_GE(cut.curve_vertices[0].back().index(), l.base().n_vertices());  // a new vertex on the edge
  }
}

TEST(ValidateLayout, corners_inside_edges_are_checked) {
  PatchLayout l = test::two_quads_at_an_edge_point();
  const SurfacePoint p = l.corners()[4].point;
  {  // the same point on the other halfedge is the same corner
    PatchLayout twin = l;
    test::tamper(twin, [&](LayoutTables& t) { t.corners.push_back({SurfacePoint::on_edge(l.base().opposite(p.halfedge), 1 - p.t), true}); });
    EXPECT_VIOLATION(validate_layout(twin), "corners 4 and 5 are both at a point on the edge");
  }
  {  // a curve that does not end at its corner's point
    PatchLayout moved = l;
    test::tamper(moved, [&](LayoutTables& t) { t.corners[4].point.t = p.t == 0.5 ? 0.25 : 0.5; });
    EXPECT_VIOLATION(validate_layout(moved), "curve 0: its path ends at a point on the edge", "not at its end corner 4");
  }
  {  // a corner outside the mesh
    PatchLayout bad = l;
    test::tamper(bad, [&](LayoutTables& t) { t.corners[4].point = SurfacePoint::on_edge(p.halfedge, 1.5); });
    EXPECT_VIOLATION(validate_layout(bad), "corner 4 has edge parameter t = 1.5");
  }
}

TEST(ValidateLayout, dead_elements_are_ignored) {
  // Given a valid layout with a dead corner, curve and patch that nothing refers to
  PatchLayout l = four_quads();
  const CornerId c = l.add_corner(Vertex(10));
  const CurveId k = l.add_curve(c, CornerId(0), {SurfacePoint::at_vertex(Vertex(10)), SurfacePoint::at_vertex(Vertex(0))});
  test::tamper(l, [&](LayoutTables& t) {
    t.patches.push_back({{{k, true}}, false});
    t.corners[c.index()].alive = false;
    t.curves[k.index()].alive = false;
  });
  // it stays valid
  const auto v = validate_layout(l);
  EXPECT_TRUE(v.empty()) << list_violations(v);
}

// --- broken layouts: each is caught with a message naming the problem

TEST(ValidateLayout, clockwise_sides_are_caught) {
  for (std::size_t p : {0u, 2u}) {
    PatchLayout l = four_quads();
    std::vector<PatchSide> sides = l.patches()[p].sides;
    std::reverse(sides.begin(), sides.end());
    for (PatchSide& s : sides) s.forward = !s.forward;
    replace_sides(l, p, sides);
    EXPECT_VIOLATION(validate_layout(l), "patch " + id(p), "clockwise");
  }
}

TEST(ValidateLayout, clockwise_triangle_on_a_sphere_is_caught) {
  PatchLayout l = octahedron(2);
  std::vector<PatchSide> sides = l.patches()[5].sides;
  std::reverse(sides.begin(), sides.end());
  for (PatchSide& s : sides) s.forward = !s.forward;
  replace_sides(l, 5, sides);
  EXPECT_VIOLATION(validate_layout(l), "patch 5", "clockwise");
}

TEST(ValidateLayout, curves_crossing_at_a_vertex_are_caught) {
  // The main diagonal of the grid crosses the walked anti-diagonal (curve 0) at the centre.
  const int n = 8;
  PatchLayout l = two_triangles(n);
  const CurveId k = l.add_curve(CornerId(0), CornerId(2), grid_line(n, grid_vertex(n, 0, 0), grid_vertex(n, n, n)));
  const auto v = validate_layout(l);
  EXPECT_VIOLATION(v, "curves 0 and " + id(k.index()), "meet", "away from a shared corner");
}

TEST(ValidateLayout, curves_crossing_inside_faces_are_caught) {
  // A curve from +z to -z over the sphere crosses the equator (inside faces, at a shared vertex, or
  // through an edge the equator runs along).
  PatchLayout l = octahedron(3);
  const SurfaceMesh& m = l.base();
  const Vertex top = l.corner(CornerId(4)).point.vertex, bottom = l.corner(CornerId(5)).point.vertex;
  const auto walk = test::plane_route([](const Vec3& a, const Vec3&) { return Vec3(a + Vec3(1, 2, 0)); })(m, top, bottom);
  ASSERT_FALSE(walk.empty());
  l.add_curve(CornerId(4), CornerId(5), walk);
  const auto v = validate_layout(l);
  const bool crossing = has_violation(v, {"cross"}) || has_violation(v, {"meet"});
  EXPECT_TRUE(crossing) << list_violations(v);
}

TEST(ValidateLayout, patches_with_two_or_five_sides_are_caught) {
  // Given the square as one patch bounded by its boundary in 5 (then 2) curves
  for (const std::vector<std::pair<int, int>>& corners :
       {std::vector<std::pair<int, int>>{{0, 0}, {4, 0}, {8, 0}, {8, 8}, {0, 8}}, std::vector<std::pair<int, int>>{{0, 0}, {8, 8}}}) {
    const int n = 8;
    test::LayoutBuilder b(test::make_mesh(shapes::plane_grid(n, n)));
    std::vector<CornerId> cycle;
    for (auto [i, j] : corners) cycle.push_back(b.corner(grid_vertex(n, i, j)));
    // Paths along the boundary, counter-clockwise, through the square's corners.
    const test::Route along_boundary = [n](const SurfaceMesh&, Vertex a, Vertex z) {
      std::vector<SurfacePoint> path;
      auto at = [n](Vertex v) { return std::pair{v.value() % (n + 1), v.value() / (n + 1)}; };
      auto [i, j] = at(a);
      path.push_back(SurfacePoint::at_vertex(a));
      while (Vertex(grid_vertex(n, i, j)) != z) {
        if (j == 0 && i < n) ++i;
        else if (i == n && j < n) ++j;
        else if (j == n && i > 0) --i;
        else --j;
        path.push_back(SurfacePoint::at_vertex(grid_vertex(n, i, j)));
      }
      return path;
    };
    // (made directly: the builder would reuse a curve between the same two corners)
    PatchLayout& l = b.layout();
    std::vector<PatchSide> sides;
    for (std::size_t i = 0; i < cycle.size(); ++i) {
      const CornerId from = cycle[i], to = cycle[(i + 1) % cycle.size()];
      sides.push_back({l.add_curve(from, to, along_boundary(l.base(), l.corner(from).point.vertex, l.corner(to).point.vertex)), true});
    }
    l.add_patch(sides);
    l.update_wings();
    // then the side count is the only thing wrong
    const auto v = validate_layout(l);
    EXPECT_VIOLATION(v, "patch 0 has " + id(corners.size()) + " sides");
    EXPECT_EQ(v.size(), 1u) << list_violations(v);
  }
}

TEST(ValidateLayout, a_patch_cut_down_to_two_sides_is_caught) {
  PatchLayout l = two_triangles();
  test::tamper(l, [](LayoutTables& t) { t.patches[0].sides.pop_back(); });
  EXPECT_VIOLATION(validate_layout(l), "patch 0 has 2 sides");
}

TEST(ValidateLayout, sides_that_do_not_meet_are_caught) {
  PatchLayout l = four_quads();
  std::vector<PatchSide> sides = l.patches()[0].sides;
  std::swap(sides[1], sides[2]);
  replace_sides(l, 0, sides);
  EXPECT_VIOLATION(validate_layout(l), "patch 0: side 0", "consecutive sides must meet");
}

TEST(ValidateLayout, a_boundary_curve_inside_the_mesh_is_caught) {
  // The curve between SW and SE claims to have nothing on its right.
  PatchLayout l = four_quads();
  const CurveId k = l.patches()[0].sides[1].curve;
  test::tamper(l, [&](LayoutTables& t) { t.curves[k.index()].right = PatchId(); });
  const auto v = validate_layout(l);
  EXPECT_VIOLATION(v, "curve " + id(k.index()) + " has no right patch", "inside the mesh");
}

TEST(ValidateLayout, a_mesh_boundary_without_curves_is_caught) {
  // Given the two triangles with the bottom boundary curve moved off the boundary:
  const int n = 8;
  PatchLayout l = two_triangles(n);
  // bottom curve (1) rerouted one row up: the row of faces below it belongs to no patch
  std::vector<SurfacePoint> path;
  path.push_back(SurfacePoint::at_vertex(grid_vertex(n, 0, 0)));
  for (int i = 1; i < n; ++i) path.push_back(SurfacePoint::at_vertex(grid_vertex(n, i, 1)));
  path.push_back(SurfacePoint::at_vertex(grid_vertex(n, n - 1, 0)));
  path.push_back(SurfacePoint::at_vertex(grid_vertex(n, n, 0)));
  l.set_path(CurveId(1), std::move(path));
  const auto v = validate_layout(l);
  EXPECT_VIOLATION(v, "mesh-boundary edges lie on no curve");
  EXPECT_VIOLATION(v, "in no patch");
}

TEST(ValidateLayout, a_boundary_curve_with_the_mesh_on_its_right_is_caught) {
  // A lone patch whose boundary curves run clockwise around the square.
  const int n = 4;
  test::LayoutBuilder b(test::make_mesh(shapes::plane_grid(n, n)));
  const CornerId c0 = b.corner(grid_vertex(n, 0, 0)), c1 = b.corner(grid_vertex(n, 0, n)), c2 = b.corner(grid_vertex(n, n, n)),
                 c3 = b.corner(grid_vertex(n, n, 0));
  b.patch({c0, c1, c2, c3}, test::grid_route(n));
  const auto v = validate_layout(b.finish());
  EXPECT_VIOLATION(v, "with the mesh on its right");
}

TEST(ValidateLayout, a_missing_patch_is_caught) {
  PatchLayout l = four_quads();
  test::tamper(l, [](LayoutTables& t) { t.patches[2].alive = false; });
  l.update_wings();
  const auto v = validate_layout(l);
  EXPECT_VIOLATION(v, "in no patch");
  EXPECT_VIOLATION(v, "patch 2 is dead");
}

TEST(ValidateLayout, wrong_wings_are_caught) {
  PatchLayout l = four_quads();
  test::tamper(l, [](LayoutTables& t) {
    Curve& c = t.curves[t.patches[1].sides[0].curve.index()];
    std::swap(c.left_prev, c.left_next);
  });
  const auto v = validate_layout(l);
  EXPECT_VIOLATION(v, "curve " + id(l.patches()[1].sides[0].curve.index()) + ": left_prev", "winged-edge");
  // A boundary curve with a wing on its outside is wrong too.
  PatchLayout m = four_quads();
  test::tamper(m, [](LayoutTables& t) { t.curves[0].right_next = CurveId(1); });
  EXPECT_VIOLATION(validate_layout(m), "curve 0: right_next", "no patch has the curve on that side");
}

TEST(ValidateLayout, a_path_not_ending_at_its_corners_is_caught) {
  PatchLayout l = four_quads();
  test::tamper(l, [](LayoutTables& t) { t.curves[0].path.pop_back(); });
  EXPECT_VIOLATION(validate_layout(l), "curve 0: its path ends at", "end corner");
}

TEST(ValidateLayout, a_curve_through_a_corner_is_caught) {
  // The SW corner curve 0 (bottom left to bottom middle) is extended past the bottom middle corner.
  const int n = 8;
  PatchLayout l = four_quads(n);
  const CornerId far = l.add_corner(grid_vertex(n, 6, 0));
  test::tamper(l, [&](LayoutTables& t) {
    t.curves[0].end = far;
    t.curves[0].path = grid_line(n, grid_vertex(n, 0, 0), grid_vertex(n, 6, 0));
  });
  EXPECT_VIOLATION(validate_layout(l), "curve 0 passes through corner");
}

TEST(ValidateLayout, a_path_that_is_not_simple_is_caught) {
  const int n = 8;
  PatchLayout l = four_quads(n);
  std::vector<SurfacePoint> path = l.curve(CurveId(0)).path;  // (0,0) .. (4,0): up to (1,1) and back to (1,0) on the way
  path.insert(path.begin() + 2, {SurfacePoint::at_vertex(grid_vertex(n, 1, 1)), SurfacePoint::at_vertex(grid_vertex(n, 1, 0))});
  l.set_path(CurveId(0), std::move(path));
  EXPECT_VIOLATION(validate_layout(l), "curve 0", "not simple");
}

TEST(ValidateLayout, dangling_references_are_caught) {
  PatchLayout l = four_quads();
  test::tamper(l, [](LayoutTables& t) {
    t.curves[0].start = CornerId(99);
    t.patches[1].sides[2].curve = CurveId(-1);
  });
  l.add_corner(Vertex(3));
  const auto v = validate_layout(l);
  EXPECT_VIOLATION(v, "curve 0: its start corner 99 is out of range");
  EXPECT_VIOLATION(v, "patch 1: side 2 names no curve");
  EXPECT_VIOLATION(v, "corner " + id(l.corners().size() - 1) + " is the end of no curve");
}

TEST(ValidateLayout, or_throw_lists_every_violation) {
  PatchLayout l = four_quads();
  test::tamper(l, [](LayoutTables& t) { t.patches[2].alive = false; });
  const auto v = validate_layout(l);
  ASSERT_GE(v.size(), 2u);
  try {
    validate_layout_or_throw(l);
    FAIL() << "no error";
  } catch (const TopologyError& e) {
    for (const auto& x : v) EXPECT_NE(std::string(e.what()).find(x.message), std::string::npos) << x.message;
  }
}

}  // namespace meshfit

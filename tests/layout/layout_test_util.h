#pragma once
// Layouts built by hand on meshes made in code, for the layout tests.

#include <algorithm>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "meshfit/layout/patch_layout.h"
#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/shapes.h"
#include "meshfit/layout/plane_walk.h"

namespace meshfit::test {

inline std::shared_ptr<const SurfaceMesh> make_mesh(const PolygonSoup& soup) {
  return std::make_shared<const SurfaceMesh>(build_mesh_or_throw(soup).mesh);
}

inline Vertex nearest_vertex(const SurfaceMesh& m, const Vec3& p) {
  Vertex best(0);
  for (std::size_t v = 0; v < m.n_vertices(); ++v)
    if ((m.position(Vertex(v)) - p).squaredNorm() < (m.position(best) - p).squaredNorm()) best = Vertex(v);
  return best;
}

//! A path between two corners; `routes` decide how each new curve runs.
using Route = std::function<std::vector<SurfacePoint>(const SurfaceMesh&, Vertex from, Vertex to)>;

//! The walk along the plane through a, b and a + `up` (flat meshes: up = z; spheres: through the centre).
inline Route plane_route(std::function<Vec3(const Vec3& a, const Vec3& b)> third_point) {
  return [third_point](const SurfaceMesh& m, Vertex a, Vertex b) {
    const Vec3 pa = m.position(a), pb = m.position(b);
    const auto plane = plane_through(pa, pb, third_point(pa, pb));
    EXPECT_TRUE(plane) << "degenerate plane";
    if (!plane) return std::vector<SurfacePoint>{};
    const PlaneWalkResult r = walk_plane(m, a, b, plane->first, plane->second);
    EXPECT_TRUE(r.ok()) << r.failure;
    return r.points;
  };
}

//! Builds a layout from patches given as corner cycles (counter-clockwise); a curve is made the
//! first time two corners are joined (in that direction) and reused backward by the other patch.
class LayoutBuilder {
 public:
  explicit LayoutBuilder(std::shared_ptr<const SurfaceMesh> mesh) : layout_(std::move(mesh)) {}

  CornerId corner(Vertex v) { return layout_.add_corner(v); }
  CornerId corner(const SurfacePoint& p) { return layout_.add_corner(p); }

  PatchId patch(const std::vector<CornerId>& cycle, const Route& route) {
    std::vector<PatchSide> sides;
    for (std::size_t i = 0; i < cycle.size(); ++i) {
      const CornerId a = cycle[i], b = cycle[(i + 1) % cycle.size()];
      if (auto it = curves_.find({a.value(), b.value()}); it != curves_.end()) {
        sides.push_back({it->second, true});
      } else if (auto jt = curves_.find({b.value(), a.value()}); jt != curves_.end()) {
        sides.push_back({jt->second, false});
      } else {
        const SurfaceMesh& m = layout_.base();
        const CurveId k = layout_.add_curve(a, b, route(m, layout_.corner(a).point.vertex, layout_.corner(b).point.vertex));
        curves_[{a.value(), b.value()}] = k;
        sides.push_back({k, true});
      }
    }
    return layout_.add_patch(std::move(sides));
  }

  //! The curve from a to b (either direction), invalid if there is none.
  CurveId curve(CornerId a, CornerId b) const {
    if (auto it = curves_.find({a.value(), b.value()}); it != curves_.end()) return it->second;
    if (auto it = curves_.find({b.value(), a.value()}); it != curves_.end()) return it->second;
    return CurveId();
  }

  PatchLayout finish() {
    layout_.update_wings();
    return layout_;
  }
  PatchLayout& layout() { return layout_; }

 private:
  PatchLayout layout_;
  std::map<std::pair<int, int>, CurveId> curves_;
};

//! Changes `l`'s tables directly, past the mutators and their checks (for the layouts the
//! validator must refuse); the wings stay as `f` leaves them.
template <class F>
void tamper(PatchLayout& l, F&& f) {
  LayoutTables t = l.tables();
  f(t);
  std::vector<Vec3> user = l.user_corners;
  l = PatchLayout::adopt(l.base_ptr(), std::move(t));
  l.user_corners = std::move(user);
}

// --- the unit-square grid: vertex (i, j) is at (i / n, j / n)

inline Vertex grid_vertex(int n, int i, int j) { return Vertex(j * (n + 1) + i); }

//! The straight chain of grid vertices from a to b (a row, a column or a diagonal of the grid).
inline std::vector<SurfacePoint> grid_line(int n, Vertex a, Vertex b) {
  const int ia = a.value() % (n + 1), ja = a.value() / (n + 1), ib = b.value() % (n + 1), jb = b.value() / (n + 1);
  const int steps = std::max(std::abs(ib - ia), std::abs(jb - ja));
  std::vector<SurfacePoint> path;
  for (int s = 0; s <= steps; ++s)
    path.push_back(SurfacePoint::at_vertex(grid_vertex(n, ia + (ib - ia) * s / steps, ja + (jb - ja) * s / steps)));
  return path;
}

inline Route grid_route(int n) {
  return [n](const SurfaceMesh&, Vertex a, Vertex b) { return grid_line(n, a, b); };
}

//! (a) The grid cut into 4 quads by the lines x = 1/2 and y = 1/2 (n even): 9 corners, 12 curves.
//! Patches 0..3 are SW, SE, NE, NW.
inline PatchLayout four_quads(int n = 8) {
  LayoutBuilder b(make_mesh(shapes::plane_grid(n, n)));
  const int h = n / 2;
  auto c = [&](int i, int j) { return b.corner(grid_vertex(n, i, j)); };
  const CornerId sw = c(0, 0), s = c(h, 0), se = c(n, 0), e = c(n, h), ne = c(n, n), nn = c(h, n), nw = c(0, n), w = c(0, h),
                 mid = c(h, h);
  const Route r = grid_route(n);
  b.patch({sw, s, mid, w}, r);
  b.patch({s, se, e, mid}, r);
  b.patch({mid, e, ne, nn}, r);
  b.patch({w, mid, nn, nw}, r);
  return b.finish();
}

//! (b) The grid cut into two triangles by the anti-diagonal from (1, 0) to (0, 1), walked along a
//! plane (so its path has points inside edges). Patch 0 is the lower-left triangle.
inline PatchLayout two_triangles(int n = 8) {
  LayoutBuilder b(make_mesh(shapes::plane_grid(n, n)));
  const CornerId c00 = b.corner(grid_vertex(n, 0, 0)), c10 = b.corner(grid_vertex(n, n, 0)), c11 = b.corner(grid_vertex(n, n, n)),
                 c01 = b.corner(grid_vertex(n, 0, n));
  const Route walk = plane_route([](const Vec3& a, const Vec3&) { return Vec3(a + Vec3::UnitZ()); });
  const Route line = grid_route(n);
  // The anti-diagonal first, along the plane; the rest along grid lines.
  b.layout().add_curve(c10, c01, walk(b.layout().base(), b.layout().corner(c10).point.vertex, b.layout().corner(c01).point.vertex));
  PatchLayout& l = b.layout();
  const CurveId bottom = l.add_curve(c00, c10, line(l.base(), l.corner(c00).point.vertex, l.corner(c10).point.vertex));
  const CurveId right = l.add_curve(c10, c11, line(l.base(), l.corner(c10).point.vertex, l.corner(c11).point.vertex));
  const CurveId top = l.add_curve(c11, c01, line(l.base(), l.corner(c11).point.vertex, l.corner(c01).point.vertex));
  const CurveId left = l.add_curve(c01, c00, line(l.base(), l.corner(c01).point.vertex, l.corner(c00).point.vertex));
  const CurveId diagonal(0);
  l.add_patch({{bottom, true}, {diagonal, true}, {left, true}});
  l.add_patch({{right, true}, {top, true}, {diagonal, false}});
  return b.finish();
}

//! (b') two_triangles with the diagonal split at the edge point of its path nearest the
//! middle: corner 4 is that point (inside an edge), curve 0 runs from (1, 0) to it and curve 5 on
//! to (0, 1), and both patches are quads. With `flip_end`, curve 0's last point gives the same
//! point on the opposite halfedge (1 - t).
inline PatchLayout two_quads_at_an_edge_point(int n = 8, bool flip_end = false) {
  PatchLayout l = two_triangles(n);
  const SurfaceMesh& m = l.base();
  std::vector<SurfacePoint> path = l.curves()[0].path;
  std::size_t mid = 0;
  for (std::size_t i = 1; i + 1 < path.size(); ++i)
    if (!path[i].is_vertex() && (mid == 0 || std::abs(double(i) - double(path.size()) / 2) < std::abs(double(mid) - double(path.size()) / 2)))
      mid = i;
  EXPECT_GT(mid, 0u) << "the diagonal has no edge point";
  l.split_curve(CurveId(0), mid);
  if (flip_end)
    tamper(l, [&](LayoutTables& t) {
      SurfacePoint& end = t.curves[0].path.back();
      end = SurfacePoint::on_edge(m.opposite(end.halfedge), 1 - end.t);
    });
  return l;
}

//! (c) The octahedral layout of an icosphere: corners at the vertices nearest to +-x, +-y, +-z,
//! curves walked along planes through the centre, 8 triangle patches.
inline PatchLayout octahedron(int level = 3) {
  LayoutBuilder b(make_mesh(shapes::icosphere(level)));
  const SurfaceMesh& m = b.layout().base();
  CornerId axis[3][2];  // axis[k][0] at +e_k, axis[k][1] at -e_k
  for (int k = 0; k < 3; ++k)
    for (int s = 0; s < 2; ++s) axis[k][s] = b.corner(nearest_vertex(m, (s == 0 ? 1.0 : -1.0) * Vec3::Unit(k)));
  const Route walk = plane_route([](const Vec3&, const Vec3&) { return Vec3::Zero(); });
  for (int sx = 0; sx < 2; ++sx)
    for (int sy = 0; sy < 2; ++sy)
      for (int sz = 0; sz < 2; ++sz) {
        const CornerId x = axis[0][sx], y = axis[1][sy], z = axis[2][sz];
        // x, y, z is counter-clockwise seen from outside when the octant's sign product is positive.
        if ((sx + sy + sz) % 2 == 0) b.patch({x, y, z}, walk);
        else b.patch({x, z, y}, walk);
      }
  return b.finish();
}

//! The unit square as one quad patch: corners at the grid's four corners, sides along the boundary.
inline PatchLayout one_quad(int n = 8) {
  LayoutBuilder b(make_mesh(shapes::plane_grid(n, n)));
  auto c = [&](int i, int j) { return b.corner(grid_vertex(n, i, j)); };
  const CornerId a = c(0, 0), e = c(n, 0), f = c(n, n), g = c(0, n);
  b.patch({a, e, f, g}, grid_route(n));
  return b.finish();
}

//! The unit square as a triangle (left half: corners (0,0), (1/2,0), (1/2,1); its third side runs
//! along the top and the left boundary) beside a quad (the right half). n even.
inline PatchLayout triangle_beside_quad(int n = 8) {
  LayoutBuilder b(make_mesh(shapes::plane_grid(n, n)));
  const int h = n / 2;
  auto c = [&](int i, int j) { return b.corner(grid_vertex(n, i, j)); };
  const CornerId a = c(0, 0), bottom = c(h, 0), se = c(n, 0), ne = c(n, n), top = c(h, n);
  b.patch({bottom, se, ne, top}, grid_route(n));
  // The triangle's side from `top` to `a`: along the top row to (0, 1), then down the left column.
  PatchLayout& l = b.layout();
  std::vector<SurfacePoint> around = grid_line(n, grid_vertex(n, h, n), grid_vertex(n, 0, n));
  const std::vector<SurfacePoint> down = grid_line(n, grid_vertex(n, 0, n), grid_vertex(n, 0, 0));
  around.insert(around.end(), down.begin() + 1, down.end());
  const CurveId back = l.add_curve(top, a, std::move(around));
  const CurveId first = l.add_curve(a, bottom, grid_line(n, grid_vertex(n, 0, 0), grid_vertex(n, h, 0)));
  l.add_patch({{first, true}, {b.curve(bottom, top), false}, {back, true}});
  return b.finish();
}

//! The unit square as a quad (the middle third: corners (1/3,0), (2/3,0), (2/3,1), (1/3,1)) between
//! two triangles: the left one with corners (0,0), (1/3,0), (1/3,1), its third side along the top
//! and the left boundary; the right one with corners (2/3,0), (1,0), (2/3,1), its second side up
//! the right boundary and along the top. n a multiple of 3. Patches: 0 the quad, 1 left, 2 right.
inline PatchLayout triangles_either_side_of_a_quad(int n = 12) {
  LayoutBuilder b(make_mesh(shapes::plane_grid(n, n)));
  const int t = n / 3;
  auto c = [&](int i, int j) { return b.corner(grid_vertex(n, i, j)); };
  const CornerId a = c(0, 0), b1 = c(t, 0), b2 = c(2 * t, 0), se = c(n, 0), t1 = c(t, n), t2 = c(2 * t, n);
  b.patch({b1, b2, t2, t1}, grid_route(n));
  PatchLayout& l = b.layout();
  auto joined = [&](Vertex from, Vertex via, Vertex to) {
    std::vector<SurfacePoint> path = grid_line(n, from, via);
    const std::vector<SurfacePoint> rest = grid_line(n, via, to);
    path.insert(path.end(), rest.begin() + 1, rest.end());
    return path;
  };
  const CurveId left_back = l.add_curve(t1, a, joined(grid_vertex(n, t, n), grid_vertex(n, 0, n), grid_vertex(n, 0, 0)));
  const CurveId left_bottom = l.add_curve(a, b1, grid_line(n, grid_vertex(n, 0, 0), grid_vertex(n, t, 0)));
  l.add_patch({{left_bottom, true}, {b.curve(b1, t1), false}, {left_back, true}});
  const CurveId right_bottom = l.add_curve(b2, se, grid_line(n, grid_vertex(n, 2 * t, 0), grid_vertex(n, n, 0)));
  const CurveId right_up = l.add_curve(se, t2, joined(grid_vertex(n, n, 0), grid_vertex(n, n, n), grid_vertex(n, 2 * t, n)));
  l.add_patch({{right_bottom, true}, {right_up, true}, {b.curve(b2, t2), false}});
  return b.finish();
}

//! The unit square (corners (0,0), (1,0), (1,1/2), (1,1), (0,1): five boundary curves) with a
//! triangle inside (corners (1/3,1/3), (2/3,1/3), (1/2,2/3)) and four quads around it: below, right
//! (from (1,0) to (1,1/2)), above (three boundary corners and the triangle's top) and left. Every
//! curve is straight (walked along the plane). The triangle is patch 4. n a multiple of 6.
inline PatchLayout triangle_inside_quads(int n = 12) {
  LayoutBuilder b(make_mesh(shapes::plane_grid(n, n)));
  auto c = [&](int i, int j) { return b.corner(grid_vertex(n, i, j)); };
  const int t = n / 3, h = n / 2;
  const CornerId p0 = c(0, 0), p1 = c(n, 0), p2 = c(n, h), p3 = c(n, n), p4 = c(0, n), a = c(t, t), bb = c(2 * t, t), top = c(h, 2 * t);
  const Route straight = plane_route([](const Vec3& x, const Vec3&) { return Vec3(x + Vec3(0, 0, 1)); });
  b.patch({p0, p1, bb, a}, straight);
  b.patch({p1, p2, top, bb}, straight);
  b.patch({p2, p3, p4, top}, straight);
  b.patch({p4, p0, a, top}, straight);
  b.patch({a, bb, top}, straight);
  return b.finish();
}

//! Total area of a mesh's faces.
inline double mesh_area(const SurfaceMesh& m) {
  double a = 0;
  for (std::size_t f = 0; f < m.n_faces(); ++f) a += m.face_area(Face(f));
  return a;
}

//! The layout is valid, every live patch has positive area and together they cover the mesh.
inline void expect_valid_cover(const PatchLayout& layout) {
  const auto violations = validate_layout(layout);
  for (const auto& v : violations) ADD_FAILURE() << v.message;
  if (!violations.empty()) return;
  const CutLayout cut = layout.cut();
  std::vector<double> area(layout.patches().size(), 0.0);
  for (std::size_t f = 0; f < cut.mesh.n_faces(); ++f) area[cut.face_patch[f].index()] += cut.mesh.face_area(Face(f));
  double total = 0;
  for (std::size_t p = 0; p < area.size(); ++p) {
    if (layout.patches()[p].alive) {
      EXPECT_GT(area[p], 0.0) << "patch " << p;
    }
    total += area[p];
  }
  const double want = mesh_area(layout.base());
  EXPECT_NEAR(total, want, 1e-9 * want);
}

//! True when some violation's message contains every part.
inline bool has_violation(const std::vector<LayoutViolation>& violations, const std::vector<std::string>& parts) {
  for (const auto& v : violations) {
    bool all = true;
    for (const auto& p : parts) all = all && v.message.find(p) != std::string::npos;
    if (all) return true;
  }
  return false;
}

inline std::string list_violations(const std::vector<LayoutViolation>& violations) {
  std::string s;
  for (const auto& v : violations) s += "\n  " + v.message;
  return s.empty() ? " (none)" : s;
}

//! Same ids, alive flags and, for live elements, the same data.
inline void expect_same_layout(const PatchLayout& a, const PatchLayout& b) {
  ASSERT_EQ(a.base().n_faces(), b.base().n_faces()) << "the layouts belong to different meshes";
  EXPECT_EQ(a.user_corners, b.user_corners);
  ASSERT_EQ(a.corners().size(), b.corners().size());
  ASSERT_EQ(a.curves().size(), b.curves().size());
  ASSERT_EQ(a.patches().size(), b.patches().size());
  for (std::size_t i = 0; i < a.corners().size(); ++i) {
    EXPECT_EQ(a.corners()[i].alive, b.corners()[i].alive) << "corner " << i;
    if (a.corners()[i].alive) {
      const SurfacePoint &p = a.corners()[i].point, &q = b.corners()[i].point;
      EXPECT_EQ(p.vertex, q.vertex) << "corner " << i;
      EXPECT_EQ(p.halfedge, q.halfedge) << "corner " << i;
      EXPECT_EQ(p.t, q.t) << "corner " << i;  // bitwise
    }
  }
  for (std::size_t i = 0; i < a.curves().size(); ++i) {
    const Curve &x = a.curves()[i], &y = b.curves()[i];
    EXPECT_EQ(x.alive, y.alive) << "curve " << i;
    if (!x.alive) continue;
    EXPECT_EQ(x.start, y.start) << "curve " << i;
    EXPECT_EQ(x.end, y.end) << "curve " << i;
    EXPECT_EQ(x.left, y.left) << "curve " << i;
    EXPECT_EQ(x.right, y.right) << "curve " << i;
    EXPECT_EQ(x.left_prev, y.left_prev) << "curve " << i;
    EXPECT_EQ(x.left_next, y.left_next) << "curve " << i;
    EXPECT_EQ(x.right_prev, y.right_prev) << "curve " << i;
    EXPECT_EQ(x.right_next, y.right_next) << "curve " << i;
    ASSERT_EQ(x.path.size(), y.path.size()) << "curve " << i;
    for (std::size_t k = 0; k < x.path.size(); ++k) {
      EXPECT_EQ(x.path[k].vertex, y.path[k].vertex) << "curve " << i << " point " << k;
      EXPECT_EQ(x.path[k].halfedge, y.path[k].halfedge) << "curve " << i << " point " << k;
      EXPECT_EQ(x.path[k].t, y.path[k].t) << "curve " << i << " point " << k;  // bitwise, not nearly
    }
  }
  for (std::size_t i = 0; i < a.patches().size(); ++i) {
    EXPECT_EQ(a.patches()[i].alive, b.patches()[i].alive) << "patch " << i;
    if (a.patches()[i].alive) {
      EXPECT_EQ(a.patches()[i].sides, b.patches()[i].sides) << "patch " << i;
    }
  }
}

//! The same cut mesh (positions bitwise, triangles, opposites), face origins and patches, and chains.
inline void expect_same_cut(const CutLayout& a, const CutLayout& b) {
  const SurfaceMesh &m = a.mesh, &n = b.mesh;
  ASSERT_EQ(m.n_vertices(), n.n_vertices());
  ASSERT_EQ(m.n_faces(), n.n_faces());
  EXPECT_TRUE(std::equal(m.positions().begin(), m.positions().end(), n.positions().begin()));
  EXPECT_TRUE(std::equal(m.triangles().begin(), m.triangles().end(), n.triangles().begin()));
  for (std::size_t h = 0; h < m.n_halfedges(); ++h) ASSERT_EQ(m.opposite(Halfedge(h)), n.opposite(Halfedge(h))) << "halfedge " << h;
  EXPECT_EQ(a.face_origin, b.face_origin);
  EXPECT_EQ(a.face_patch, b.face_patch);
  EXPECT_EQ(a.curve_vertices, b.curve_vertices);
}

}  // namespace meshfit::test

#include "meshfit/layout/cut_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "meshfit/core/error.h"
#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/shapes.h"

namespace meshfit {
namespace {

SurfaceMesh grid(int n) { return build_mesh_or_throw(shapes::plane_grid(n, n)).mesh; }

// The points where the line y = c crosses the mesh's edges, ordered along x: a walk across faces.
std::vector<SurfacePoint> horizontal_line(const SurfaceMesh& m, double c) {
  std::vector<std::pair<double, SurfacePoint>> hits;
  for (std::size_t e = 0; e < m.n_edges(); ++e) {
    const Halfedge h = m.halfedge(Edge(e));
    const Vec3 a = m.position(m.from_vertex(h)), b = m.position(m.to_vertex(h));
    if ((a.y() - c) * (b.y() - c) >= 0) continue;
    const double t = (c - a.y()) / (b.y() - a.y());
    hits.emplace_back((1 - t) * a.x() + t * b.x(), SurfacePoint::on_edge(h, t));
  }
  std::sort(hits.begin(), hits.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<SurfacePoint> out;
  for (const auto& [x, p] : hits) out.push_back(p);
  return out;
}

bool has_edge(const SurfaceMesh& m, Vertex a, Vertex b) {
  bool found = false;
  m.for_each_outgoing(a, [&](Halfedge h) { found |= m.to_vertex(h) == b; });
  m.for_each_outgoing(b, [&](Halfedge h) { found |= m.to_vertex(h) == a; });
  return found;
}

double area(const SurfaceMesh& m) {
  double s = 0;
  for (std::size_t f = 0; f < m.n_faces(); ++f) s += m.face_area(Face(f));
  return s;
}

}  // namespace

TEST(CutMesh, straight_cut_becomes_a_chain_of_edges) {
  // Given a grid and the line y = 0.37 across it
  const SurfaceMesh m = grid(10);
  const std::vector<std::vector<SurfacePoint>> curves = {horizontal_line(m, 0.37)};
  // When the mesh is cut along it
  const CutResult cut = cut_mesh(m, curves);
  // Then the curve is a chain of edges of the new mesh, on the line, and no face straddles it
  ASSERT_EQ(cut.curves.size(), 1u);
  const auto& chain = cut.curves[0];
  ASSERT_GE(chain.size(), 2u);
  for (std::size_t i = 0; i + 1 < chain.size(); ++i) EXPECT_TRUE(has_edge(cut.mesh, chain[i], chain[i + 1])) << i;
  for (Vertex v : chain) EXPECT_NEAR(cut.mesh.position(v).y(), 0.37, 1e-14);
  for (std::size_t f = 0; f < cut.mesh.n_faces(); ++f) {
    double lo = 1e9, hi = -1e9;
    for (Vertex v : cut.mesh.vertices(Face(f))) {
      lo = std::min(lo, cut.mesh.position(v).y() - 0.37);
      hi = std::max(hi, cut.mesh.position(v).y() - 0.37);
    }
    EXPECT_FALSE(lo < -1e-12 && hi > 1e-12) << "face " << f << " straddles the cut";
  }
  // and the surface is the same: same area, old vertices unchanged, each new face inside its origin
  EXPECT_NEAR(area(cut.mesh), area(m), 1e-12);
  for (std::size_t v = 0; v < m.n_vertices(); ++v) EXPECT_EQ(cut.mesh.position(Vertex(v)), m.position(Vertex(v)));
  ASSERT_EQ(cut.face_origin.size(), cut.mesh.n_faces());
  std::vector<double> area_by_origin(m.n_faces(), 0);
  for (std::size_t f = 0; f < cut.mesh.n_faces(); ++f) area_by_origin[cut.face_origin[f].index()] += cut.mesh.face_area(Face(f));
  for (std::size_t f = 0; f < m.n_faces(); ++f) EXPECT_NEAR(area_by_origin[f], m.face_area(Face(f)), 1e-14);
  for (std::size_t f = 0; f < cut.mesh.n_faces(); ++f) EXPECT_GT(cut.mesh.face_normal(Face(f)).z(), 0.999);
}

TEST(CutMesh, points_near_vertices_snap_and_make_no_slivers) {
  const SurfaceMesh m = grid(8);
  const std::vector<std::vector<SurfacePoint>> curves = {horizontal_line(m, 0.5 + 1e-7)};
  const CutResult cut = cut_mesh(m, curves);
  // Every crossing of a horizontal edge row is within snapping distance: no new vertex is needed
  // except on diagonals, whose crossings sit right next to a vertex too.
  EXPECT_EQ(cut.mesh.n_vertices(), m.n_vertices());
  double min_area = 1e9;
  for (std::size_t f = 0; f < cut.mesh.n_faces(); ++f) min_area = std::min(min_area, cut.mesh.face_area(Face(f)));
  EXPECT_GT(min_area, 0.1 * m.face_area(Face(0)));
  for (std::size_t i = 0; i + 1 < cut.curves[0].size(); ++i) EXPECT_TRUE(has_edge(cut.mesh, cut.curves[0][i], cut.curves[0][i + 1]));
}

TEST(CutMesh, two_parallel_cuts) {
  const SurfaceMesh m = grid(4);
  std::vector<std::vector<SurfacePoint>> curves = {horizontal_line(m, 0.3), horizontal_line(m, 0.6)};
  const CutResult cut = cut_mesh(m, curves);
  ASSERT_EQ(cut.curves.size(), 2u);
  for (const auto& chain : cut.curves)
    for (std::size_t i = 0; i + 1 < chain.size(); ++i) EXPECT_TRUE(has_edge(cut.mesh, chain[i], chain[i + 1]));
  EXPECT_NEAR(area(cut.mesh), 1.0, 1e-12);
}

TEST(CutMesh, crossing_curves_are_refused) {
  const SurfaceMesh m = grid(1);  // two triangles: (0,0)(1,0)(1,1) and (0,0)(1,1)(0,1)
  // In the lower triangle: one chord from edge (0,0)-(1,0) to edge (1,0)-(1,1), the other from
  // vertex (0,0)... crossing it, to the same edge (1,0)-(1,1) further up: interleaved, so they cross.
  Halfedge bottom, right;
  for (int i = 0; i < 3; ++i) {
    const Halfedge h = m.halfedge(Face(0), i);
    const Vec3 a = m.position(m.from_vertex(h)), b = m.position(m.to_vertex(h));
    if (a.y() == 0 && b.y() == 0) bottom = h;
    if (a.x() == 1 && b.x() == 1) right = h;
  }
  ASSERT_TRUE(bottom.valid() && right.valid());
  const std::vector<std::vector<SurfacePoint>> curves = {
      {SurfacePoint::on_edge(bottom, 0.5), SurfacePoint::on_edge(right, 0.6)},
      {SurfacePoint::on_edge(bottom, 0.3), SurfacePoint::on_edge(right, 0.3)},
  };
  // The second chord from 0.3 on the bottom to 0.3 up the right: does it cross the first (0.5 -> 0.6)?
  // Along the boundary the order is bottom(0.3) < bottom(0.5) < right(0.3) < right(0.6): interleaved.
  EXPECT_THROW(cut_mesh(m, curves), InvalidInputError);
}

TEST(CutMesh, points_without_common_face_are_refused) {
  const SurfaceMesh m = grid(6);
  const std::vector<std::vector<SurfacePoint>> curves = {{SurfacePoint::at_vertex(Vertex(0)), SurfacePoint::at_vertex(Vertex(48))}};
  EXPECT_THROW(cut_mesh(m, curves), InvalidInputError);
}

}  // namespace meshfit

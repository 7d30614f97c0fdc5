// The working mesh: long edges split at their midpoints, so the input's vertices stay where they
// are, every new vertex lies on the input surface, and the size is bounded.

#include "meshfit/mesh/working_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/mesh_info.h"
#include "meshfit/mesh/shapes.h"

namespace meshfit {
namespace {

SurfaceMesh mesh_of(const PolygonSoup& soup) { return build_mesh_or_throw(soup).mesh; }

double longest_edge(const SurfaceMesh& m) {
  double longest = 0;
  for (std::size_t e = 0; e < m.n_edges(); ++e) {
    const Halfedge h = m.halfedge(Edge(e));
    longest = std::max(longest, (m.position(m.from_vertex(h)) - m.position(m.to_vertex(h))).norm());
  }
  return longest;
}

//! Distance of p from the triangle (a, b, c) (closest point by barycentric clamping, Ericson 5.1.5).
double distance_to_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).norm();
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
  const double denom = 1 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

void expect_same_topology(const SurfaceMesh& a, const SurfaceMesh& b) {
  const MeshInfo ia = compute_mesh_info(a), ib = compute_mesh_info(b);
  ASSERT_EQ(ia.components.size(), ib.components.size());
  EXPECT_EQ(ia.boundary_loops, ib.boundary_loops);
  for (std::size_t c = 0; c < ia.components.size(); ++c) EXPECT_EQ(ia.components[c].genus, ib.components[c].genus);
}

// A CAD-like tessellation: a tall open cylinder one face high, all long slivers.
TEST(WorkingMesh, long_slivers_are_cut_and_every_point_stays_on_the_input) {
  const SurfaceMesh input = mesh_of(shapes::open_cylinder(12, 1, 10.0));
  ASSERT_GT(longest_edge(input), 9.0);
  const double max_length = 0.5;
  const EdgeSplitResult r = split_long_edges(input, max_length, 1000000);
  const SurfaceMesh& m = r.mesh;
  EXPECT_LE(longest_edge(m), max_length);
  EXPECT_FALSE(r.stopped_at_max_faces);
  EXPECT_EQ(m.n_vertices(), input.n_vertices() + r.split_edges);
  // No input vertex moved or changed its index.
  for (std::size_t v = 0; v < input.n_vertices(); ++v) EXPECT_EQ(m.position(Vertex(v)), input.position(Vertex(v))) << "vertex " << v;
  // Every face lies in its input face: its three vertices are on that triangle.
  ASSERT_EQ(r.face_origin.size(), m.n_faces());
  for (std::size_t f = 0; f < m.n_faces(); ++f) {
    const auto tri = input.vertices(r.face_origin[f]);
    for (const Vertex v : m.vertices(Face(f)))
      EXPECT_LE(distance_to_triangle(m.position(v), input.position(tri[0]), input.position(tri[1]), input.position(tri[2])), 1e-12)
          << "face " << f;
  }
  double area_in = 0, area_out = 0;
  for (std::size_t f = 0; f < input.n_faces(); ++f) area_in += input.face_area(Face(f));
  for (std::size_t f = 0; f < m.n_faces(); ++f) area_out += m.face_area(Face(f));
  EXPECT_NEAR(area_out, area_in, 1e-12 * area_in);
  expect_same_topology(input, m);
}

TEST(WorkingMesh, a_mesh_fine_enough_is_the_input_itself) {
  const auto input = std::make_shared<const SurfaceMesh>(mesh_of(shapes::icosphere(3)));
  const double radius = 2 * longest_edge(*input);
  const WorkingMesh w = make_working_mesh(input, radius, 1.0);
  EXPECT_EQ(w.mesh.get(), input.get());
  EXPECT_EQ(w.split_edges, 0u);
  EXPECT_TRUE(w.face_origin.empty());
  // Off: no tile radius.
  EXPECT_EQ(make_working_mesh(input, 0.0, 1.0).mesh.get(), input.get());
}

TEST(WorkingMesh, only_the_long_edges_are_split) {
  // The unit square in 8 x 8 cells of two triangles: the cells' sides are left alone.
  const SurfaceMesh input = mesh_of(shapes::plane_grid(8, 8));
  const double edge = 1.0 / 8;
  // Edges of the grid are 1/8 and the diagonals 1/8 sqrt 2: only the diagonals are longer than 0.15.
  const EdgeSplitResult r = split_long_edges(input, 0.15, 1000000);
  EXPECT_EQ(r.split_edges, 64u);
  EXPECT_EQ(r.passes, 1);
  EXPECT_LE(longest_edge(r.mesh), edge * (1 + 1e-12));
}

TEST(WorkingMesh, the_face_budget_bounds_the_size_and_says_so) {
  const SurfaceMesh input = mesh_of(shapes::torus(16, 8));
  const EdgeSplitResult r = split_long_edges(input, 1e-4, 5000);
  EXPECT_TRUE(r.stopped_at_max_faces);
  EXPECT_LE(r.mesh.n_faces(), 5000u);
  EXPECT_GT(r.mesh.n_faces(), input.n_faces());
  expect_same_topology(input, r.mesh);
  const auto shared = std::make_shared<const SurfaceMesh>(input);
  const WorkingMesh w = make_working_mesh(shared, 1e-4, 1.0, 4.0, 0);
  EXPECT_LE(w.mesh->n_faces(), 4 * input.n_faces());
  EXPECT_TRUE(w.stopped_at_max_faces);
}

TEST(WorkingMesh, is_deterministic) {
  const SurfaceMesh input = mesh_of(shapes::holed_plate(2, 1));
  const EdgeSplitResult a = split_long_edges(input, 0.05, 1000000), b = split_long_edges(input, 0.05, 1000000);
  ASSERT_EQ(a.mesh.n_faces(), b.mesh.n_faces());
  EXPECT_TRUE(std::equal(a.mesh.triangles().begin(), a.mesh.triangles().end(), b.mesh.triangles().begin()));
  EXPECT_TRUE(std::equal(a.mesh.positions().begin(), a.mesh.positions().end(), b.mesh.positions().begin()));
}

}  // namespace
}  // namespace meshfit

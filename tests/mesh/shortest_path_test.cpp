#include "meshfit/mesh/shortest_path.h"

#include <gtest/gtest.h>

#include <cmath>

#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/shapes.h"

namespace meshfit {
namespace {

double length(const SurfaceMesh& m, const std::vector<Vertex>& path) {
  double s = 0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) s += (m.position(path[i + 1]) - m.position(path[i])).norm();
  return s;
}

bool adjacent(const SurfaceMesh& m, Vertex a, Vertex b) {
  bool found = false;
  m.for_each_outgoing(a, [&](Halfedge h) { found |= m.to_vertex(h) == b; });
  m.for_each_outgoing(b, [&](Halfedge h) { found |= m.to_vertex(h) == a; });
  return found;
}

}  // namespace

TEST(ShortestEdgePath, grid_path_is_a_chain_of_edges_with_optimal_length) {
  // On the grid (diagonals from (i,j) to (i+1,j+1)), the corner-to-corner path is the diagonal.
  const SurfaceMesh m = build_mesh_or_throw(shapes::plane_grid(6, 6)).mesh;
  const Vertex a(0), b(static_cast<std::int32_t>(m.n_vertices() - 1));
  const auto path = shortest_edge_path(m, a, b);
  ASSERT_GE(path.size(), 2u);
  EXPECT_EQ(path.front(), a);
  EXPECT_EQ(path.back(), b);
  for (std::size_t i = 0; i + 1 < path.size(); ++i) EXPECT_TRUE(adjacent(m, path[i], path[i + 1]));
  EXPECT_NEAR(length(m, path), std::sqrt(2.0), 1e-12);
}

TEST(ShortestEdgePath, boundary_edges_are_usable_both_ways) {
  // Along the bottom boundary from right to left: only boundary edges are allowed.
  const SurfaceMesh m = build_mesh_or_throw(shapes::plane_grid(5, 5)).mesh;
  const Vertex a(5), b(0);  // (1,0) and (0,0)
  EdgePathOptions o;
  o.allowed = [&](Halfedge h) { return m.is_boundary(m.edge(h)); };
  const auto path = shortest_edge_path(m, a, b, o);
  ASSERT_EQ(path.size(), 6u);
  for (Vertex v : path) EXPECT_EQ(m.position(v).y(), 0.0);
}

TEST(ShortestEdgePath, unreachable_gives_empty) {
  const SurfaceMesh m = build_mesh_or_throw(shapes::disjoint_union({shapes::icosphere(1), shapes::icosphere(1)})).mesh;
  EXPECT_TRUE(shortest_edge_path(m, Vertex(0), Vertex(static_cast<std::int32_t>(m.n_vertices() - 1))).empty());
}

}  // namespace meshfit

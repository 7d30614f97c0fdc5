#include "meshfit/mesh/surface_mesh.h"

#include <gtest/gtest.h>

#include "meshfit/core/error.h"
#include "meshfit/mesh/build_mesh.h"
#include "meshfit/mesh/shapes.h"
#include "meshfit/mesh/topology.h"

namespace meshfit {

namespace {
SurfaceMesh mesh_of(const PolygonSoup& s) { return build_mesh_or_throw(s).mesh; }
}  // namespace

TEST(SurfaceMesh, halfedge_invariants_hold) {
  for (const PolygonSoup& s : {shapes::icosphere(2), shapes::plane_grid(5, 4), shapes::open_cylinder(8, 3), shapes::torus(9, 5)}) {
    SCOPED_TRACE(s.source);
    const SurfaceMesh m = mesh_of(s);
    for (std::size_t hs = 0; hs < m.n_halfedges(); ++hs) {
      const Halfedge h(hs);
      EXPECT_EQ(m.next(m.next(m.next(h))), h);
      EXPECT_EQ(m.prev(m.next(h)), h);
      if (!m.is_boundary(h)) {
        const Halfedge o = m.opposite(h);
        EXPECT_EQ(m.opposite(o), h);
        EXPECT_EQ(m.from_vertex(o), m.to_vertex(h));
        EXPECT_EQ(m.to_vertex(o), m.from_vertex(h));
        EXPECT_EQ(m.edge(o), m.edge(h));
      }
    }
    std::vector<std::size_t> faces_at(m.n_vertices(), 0);
    for (std::size_t f = 0; f < m.n_faces(); ++f)
      for (Vertex v : m.vertices(Face(f))) ++faces_at[v.index()];
    for (std::size_t v = 0; v < m.n_vertices(); ++v) {
      EXPECT_EQ(m.valence(Vertex(v)), faces_at[v]);
      m.for_each_outgoing(Vertex(v), [&](Halfedge h) { EXPECT_EQ(m.from_vertex(h), Vertex(v)); });
    }
  }
}

TEST(SurfaceMesh, boundary_vertices_start_at_the_boundary) {
  const SurfaceMesh m = mesh_of(shapes::plane_grid(4, 4));
  std::size_t boundary = 0;
  for (std::size_t v = 0; v < m.n_vertices(); ++v)
    if (m.is_boundary(Vertex(v))) {
      ++boundary;
      EXPECT_TRUE(m.is_boundary(m.vertex_halfedge(Vertex(v))));
    }
  EXPECT_EQ(boundary, 16u);
  const auto loops = boundary_loops(m);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].size(), 16u);
  for (std::size_t i = 0; i < loops[0].size(); ++i)
    EXPECT_EQ(m.to_vertex(loops[0][i]), m.from_vertex(loops[0][(i + 1) % loops[0].size()]));
}

TEST(SurfaceMesh, from_triangles_rejects_non_manifold_input) {
  std::vector<Vec3> p = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)};
  EXPECT_THROW(SurfaceMesh::from_triangles(p, {{0, 1, 2}, {0, 1, 3}}), TopologyError);  // same direction twice
  EXPECT_THROW(SurfaceMesh::from_triangles(p, {{0, 1, 2}}), TopologyError);             // vertex 3 unused
  EXPECT_THROW(SurfaceMesh::from_triangles(p, {{0, 1, 5}, {1, 3, 2}}), TopologyError);  // out of range
  EXPECT_NO_THROW(SurfaceMesh::from_triangles(p, {{0, 1, 2}, {1, 3, 2}}));
}

TEST(SurfaceMesh, to_soup_round_trips) {
  const SurfaceMesh m = mesh_of(shapes::torus(7, 5));
  const SurfaceMesh again = mesh_of(to_soup(m));
  ASSERT_EQ(again.n_faces(), m.n_faces());
  for (std::size_t f = 0; f < m.n_faces(); ++f) EXPECT_EQ(again.triangles()[f], m.triangles()[f]);
}

}  // namespace meshfit

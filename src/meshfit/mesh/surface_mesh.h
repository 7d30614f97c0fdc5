#pragma once
//! \file
//! SurfaceMesh: an oriented 2-manifold triangle mesh, possibly with boundary, in a compact
//! half-edge (corner table) form. Halfedge `h` of face `f` is `3*f + i` and runs from the face's
//! i-th vertex to its (i+1)-th; faces are counter-clockwise seen from outside.
//! Boundary halfedges are not stored: `opposite(h)` is invalid where `h` is on the boundary.
//! Build one with `build_mesh` (checks and repairs a soup) or `SurfaceMesh::from_triangles`.

#include <array>
#include <span>
#include <vector>

#include "meshfit/core/types.h"

namespace meshfit {

struct PolygonSoup;
class SurfaceMesh;

namespace detail {
//! Internal (mesh builder, from_triangles): the mesh from connectivity that is already matched and
//! checked: `opposite` per halfedge, `vertex_halfedge` per vertex as detail::vertex_starts picks it.
SurfaceMesh assemble_surface_mesh(std::vector<Vec3> positions, std::vector<std::array<std::int32_t, 3>> triangles,
                                  std::vector<std::int32_t> opposite, std::vector<std::int32_t> vertex_halfedge);
}  // namespace detail

class SurfaceMesh {
 public:
  SurfaceMesh() = default;

  //! Builds connectivity for triangles that are already a valid oriented manifold
  //! (consistent orientation, no edge with 3+ faces, no pinched vertex, no unused vertex).
  //! \throw TopologyError when they are not.
  static SurfaceMesh from_triangles(std::vector<Vec3> positions, std::vector<std::array<std::int32_t, 3>> triangles);

  // --- sizes
  std::size_t n_vertices() const { return positions_.size(); }
  std::size_t n_faces() const { return triangles_.size(); }
  std::size_t n_halfedges() const { return 3 * triangles_.size(); }
  std::size_t n_edges() const { return edge_halfedge_.size(); }
  bool empty() const { return triangles_.empty(); }

  // --- geometry
  const Vec3& position(Vertex v) const { return positions_[v.index()]; }
  Vec3& position(Vertex v) { return positions_[v.index()]; }
  std::span<const Vec3> positions() const { return positions_; }
  std::span<const std::array<std::int32_t, 3>> triangles() const { return triangles_; }

  // --- halfedge navigation
  Face face(Halfedge h) const { return Face(h.value() / 3); }
  Halfedge halfedge(Face f, int i) const { return Halfedge(3 * f.value() + i); }
  Halfedge next(Halfedge h) const { return Halfedge(h.value() % 3 == 2 ? h.value() - 2 : h.value() + 1); }
  Halfedge prev(Halfedge h) const { return Halfedge(h.value() % 3 == 0 ? h.value() + 2 : h.value() - 1); }
  //! Invalid for a boundary halfedge.
  Halfedge opposite(Halfedge h) const { return Halfedge(opposite_[h.index()]); }
  bool is_boundary(Halfedge h) const { return opposite_[h.index()] < 0; }
  Vertex from_vertex(Halfedge h) const { return Vertex(triangles_[h.index() / 3][h.index() % 3]); }
  Vertex to_vertex(Halfedge h) const { return from_vertex(next(h)); }
  Edge edge(Halfedge h) const { return Edge(halfedge_edge_[h.index()]); }
  //! A halfedge of the edge; the one with a face on the boundary side for boundary edges.
  Halfedge halfedge(Edge e) const { return Halfedge(edge_halfedge_[e.index()]); }
  bool is_boundary(Edge e) const { return is_boundary(halfedge(e)); }

  // --- faces and vertices
  Vertex vertex(Face f, int i) const { return Vertex(triangles_[f.index()][i]); }
  std::array<Vertex, 3> vertices(Face f) const {
    const auto& t = triangles_[f.index()];
    return {Vertex(t[0]), Vertex(t[1]), Vertex(t[2])};
  }
  //! Neighbour across the i-th edge of f, invalid on the boundary.
  Face adjacent_face(Face f, int i) const {
    const Halfedge o = opposite(halfedge(f, i));
    return o.valid() ? face(o) : Face();
  }
  //! An outgoing halfedge of v; for a boundary vertex the one on the boundary, so that
  //! `ccw_rotated` from it visits every face around v once.
  Halfedge vertex_halfedge(Vertex v) const { return Halfedge(vertex_halfedge_[v.index()]); }
  bool is_boundary(Vertex v) const { return is_boundary(vertex_halfedge(v)); }
  //! The next outgoing halfedge of the same vertex, counter-clockwise; invalid past the boundary.
  Halfedge ccw_rotated(Halfedge h) const { return opposite(prev(h)); }
  //! Number of faces around v.
  std::size_t valence(Vertex v) const;

  Vec3 centroid(Face f) const;
  Vec3 face_normal(Face f) const;  //!< unit normal (zero for a degenerate face)
  double face_area(Face f) const;

  //! Axis-aligned bounding box of the vertices; both corners zero for a mesh without vertices.
  struct Box {
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
    double diagonal() const { return (hi - lo).norm(); }
  };
  Box bounding_box() const;

  //! Calls fn(h) for every outgoing halfedge of v, counter-clockwise, starting at vertex_halfedge(v).
  template <class Fn>
  void for_each_outgoing(Vertex v, Fn&& fn) const {
    const Halfedge start = vertex_halfedge(v);
    Halfedge h = start;
    do {
      fn(h);
      h = ccw_rotated(h);
    } while (h.valid() && h != start);
  }

 private:
  friend SurfaceMesh detail::assemble_surface_mesh(std::vector<Vec3>, std::vector<std::array<std::int32_t, 3>>,
                                                   std::vector<std::int32_t>, std::vector<std::int32_t>);
  std::vector<Vec3> positions_;
  std::vector<std::array<std::int32_t, 3>> triangles_;
  std::vector<std::int32_t> opposite_;         // per halfedge, -1 on the boundary
  std::vector<std::int32_t> halfedge_edge_;    // per halfedge
  std::vector<std::int32_t> edge_halfedge_;    // per edge
  std::vector<std::int32_t> vertex_halfedge_;  // per vertex
};

//! The soup of a mesh (format `generated`), e.g. to write it.
PolygonSoup to_soup(const SurfaceMesh& mesh, std::string source = "mesh");

}  // namespace meshfit

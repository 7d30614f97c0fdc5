#pragma once
//! \file
//! A point on a mesh's edge graph: a vertex, or a point inside an edge.

#include "meshfit/mesh/surface_mesh.h"

namespace meshfit {

//! Either `vertex` is valid (a mesh vertex), or `halfedge` is valid and the point is
//! `(1 - t) * from_vertex + t * to_vertex` with 0 < t < 1.
struct SurfacePoint {
  Vertex vertex;
  Halfedge halfedge;
  double t = 0;

  static SurfacePoint at_vertex(Vertex v) { return {v, Halfedge(), 0.0}; }
  static SurfacePoint on_edge(Halfedge h, double t) { return {Vertex(), h, t}; }
  bool is_vertex() const { return vertex.valid(); }
  Vec3 position(const SurfaceMesh& mesh) const {
    if (is_vertex()) return mesh.position(vertex);
    return (1 - t) * mesh.position(mesh.from_vertex(halfedge)) + t * mesh.position(mesh.to_vertex(halfedge));
  }
};

}  // namespace meshfit

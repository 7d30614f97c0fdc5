#pragma once
//! \file
//! A point on a mesh's edge graph: a vertex, or a point inside an edge.

#include <vector>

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

//! The faces that contain a point: the fan of a vertex, the one or two faces of an edge point.
inline void faces_containing(const SurfaceMesh& mesh, const SurfacePoint& p, std::vector<Face>& out) {
  out.clear();
  if (p.is_vertex()) {
    mesh.for_each_outgoing(p.vertex, [&](Halfedge h) { out.push_back(mesh.face(h)); });
  } else {
    out.push_back(mesh.face(p.halfedge));
    if (!mesh.is_boundary(p.halfedge)) out.push_back(mesh.face(mesh.opposite(p.halfedge)));
  }
}

}  // namespace meshfit

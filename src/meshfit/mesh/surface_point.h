#pragma once
//! \file
//! A point on a mesh's edge graph: a vertex, or a point inside an edge.

#include <span>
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

//! The same point written on its edge's own halfedge (`mesh.halfedge(mesh.edge(h))`, with t
//! replaced by 1 - t when it was given on the opposite halfedge); vertices are returned unchanged.
//! Two points are the same exactly when their canonical forms are equal.
inline SurfacePoint canonical_point(const SurfaceMesh& mesh, const SurfacePoint& p) {
  if (p.is_vertex()) return p;
  const Halfedge h = mesh.halfedge(mesh.edge(p.halfedge));
  return h == p.halfedge ? p : SurfacePoint::on_edge(h, 1 - p.t);
}

//! Whether a and b are the same point: the same vertex, or the same edge point given on either of
//! its edge's halfedges (compared exactly in canonical form).
inline bool same_point(const SurfaceMesh& mesh, const SurfacePoint& a, const SurfacePoint& b) {
  if (a.is_vertex() != b.is_vertex()) return false;
  if (a.is_vertex()) return a.vertex == b.vertex;
  if (a.halfedge == b.halfedge) return a.t == b.t;
  const SurfacePoint ca = canonical_point(mesh, a), cb = canonical_point(mesh, b);
  return ca.halfedge == cb.halfedge && ca.t == cb.t;
}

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

//! The length of a path of surface points: the sum of its segments' lengths in space.
inline double path_length(const SurfaceMesh& mesh, std::span<const SurfacePoint> path) {
  double total = 0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) total += (path[i + 1].position(mesh) - path[i].position(mesh)).norm();
  return total;
}

}  // namespace meshfit

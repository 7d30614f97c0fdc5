#pragma once
//! \file
//! Smoothing a path by plane intersection (paper §2.3, Fig. 2): the curve between two vertices
//! A and B is the intersection of the mesh with a plane through A and B, followed face to face.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "meshfit/mesh/surface_mesh.h"
#include "meshfit/mesh/surface_point.h"

namespace meshfit {

struct PlaneWalkOptions {
  //! Faces the walk may enter (all when empty).
  std::function<bool(Face)> allowed;
  //! Vertices closer to the plane than this fraction of the mean edge length around them count as on it.
  double on_plane_fraction = 1e-9;
  //! Give up after this many faces (0: 4 * number of faces).
  std::size_t max_steps = 0;
};

struct PlaneWalkResult {
  std::vector<SurfacePoint> points;  //!< from A to B; empty when the walk failed
  std::string failure;               //!< why it failed ("left the allowed faces", ...)
  bool ok() const { return !points.empty(); }
};

//! Walks from vertex `a` along the zero set of a function that is linear on each face (given by its
//! values at the vertices, which the caller snaps to exactly 0 where it counts as zero) until `end`:
//! a vertex, or a point inside an edge, reached when the zero set crosses that edge. Each direction
//! the zero set leaves `a` in is tried, the one heading towards `end` first.
PlaneWalkResult walk_zero_set(const SurfaceMesh& mesh, Vertex a, const SurfacePoint& end, const std::function<double(Vertex)>& value,
                              const PlaneWalkOptions& options = {});

//! `walk_zero_set` from any surface point: a vertex, or a point inside an edge that the zero set
//! crosses there (the edge's ends on opposite sides); from an edge point the zero set is followed
//! into each of the edge's faces in turn.
PlaneWalkResult walk_zero_set(const SurfaceMesh& mesh, const SurfacePoint& start, const SurfacePoint& end,
                              const std::function<double(Vertex)>& value, const PlaneWalkOptions& options = {});

//! The plane through a, b and c; nothing when they are (nearly) collinear.
std::optional<std::pair<Vec3, Vec3>> plane_through(const Vec3& a, const Vec3& b, const Vec3& c);

//! Walks from vertex `a` to vertex `b` along the intersection of the mesh with the plane
//! (point `origin`, unit `normal`), which must contain both. Of the two directions the plane
//! leaves `a` in, each is tried (the one heading towards `b` first) and the first that reaches
//! `b` without leaving the allowed faces or the mesh is returned.
PlaneWalkResult walk_plane(const SurfaceMesh& mesh, Vertex a, Vertex b, const Vec3& origin, const Vec3& normal,
                           const PlaneWalkOptions& options = {});

//! `walk_plane` between any two surface points on the plane (vertices, or points inside edges,
//! such as the points of a curve plane-walked before).
PlaneWalkResult walk_plane(const SurfaceMesh& mesh, const SurfacePoint& a, const SurfacePoint& b, const Vec3& origin,
                           const Vec3& normal, const PlaneWalkOptions& options = {});

}  // namespace meshfit

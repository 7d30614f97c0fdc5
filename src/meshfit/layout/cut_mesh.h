#pragma once
//! \file
//! Cutting a mesh along curves so that every curve becomes a chain of mesh edges.

#include <span>
#include <vector>

#include "meshfit/mesh/surface_mesh.h"
#include "meshfit/mesh/surface_point.h"

namespace meshfit {

struct CutOptions {
  //! A curve point inside an edge closer to an end than this fraction of the edge length is
  //! moved onto that end vertex, so the cut makes no sliver triangles.
  double snap_fraction = 0.02;
};

struct CutResult {
  //! The cut mesh: the old vertices keep their indices, new ones (on old edges) follow. Its faces
  //! are in the order of the old faces they lie in; an old face no curve crosses is copied as it was.
  //! It covers exactly the same point set as the input.
  SurfaceMesh mesh;
  std::vector<Face> face_origin;           //!< per new face, the old face it lies in
  std::vector<std::vector<Vertex>> curves;  //!< per input curve, its chain of new-mesh vertices
};

//! A point as cut_mesh will use it: an edge point within `snap_fraction` of an end moved onto that
//! vertex, any other edge point on the edge's own halfedge (canonical_point).
SurfacePoint snap_point(const SurfaceMesh& mesh, const SurfacePoint& p, double snap_fraction);

//! A curve's points as cut_mesh will use them: edge points within `snap_fraction` of an end moved
//! onto that vertex, edge points on the edge's own halfedge, consecutive repeats removed.
std::vector<SurfacePoint> snap_path(const SurfaceMesh& mesh, const std::vector<SurfacePoint>& path, double snap_fraction);

//! Cuts `mesh` along `curves`. Each curve is a sequence of surface points in which consecutive
//! points lie on a common face (as a walk across faces produces); curves may share end points
//! but must not cross. New vertices lie exactly on the old edges.
//! \throw InvalidInputError when two consecutive points share no face, or curves cross inside a face.
CutResult cut_mesh(const SurfaceMesh& mesh, std::span<const std::vector<SurfacePoint>> curves, const CutOptions& options = {});

}  // namespace meshfit

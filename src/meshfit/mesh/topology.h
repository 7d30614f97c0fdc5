#pragma once
//! \file
//! Connected components and boundary loops of a SurfaceMesh.

#include <vector>

#include "meshfit/mesh/surface_mesh.h"

namespace meshfit {

struct FaceComponents {
  std::vector<std::int32_t> component;  //!< per face, 0-based, numbered in order of first face
  std::size_t count = 0;
};

//! Faces connected through shared edges (which, in a manifold mesh, is the same as through vertices).
FaceComponents face_components(const SurfaceMesh& mesh);

//! Every boundary loop as its boundary halfedges in order (each runs along the loop with the
//! surface on its left); loops ordered by their smallest halfedge.
std::vector<std::vector<Halfedge>> boundary_loops(const SurfaceMesh& mesh);

//! The boundary halfedge that follows h along its loop (h must be a boundary halfedge).
Halfedge next_boundary_halfedge(const SurfaceMesh& mesh, Halfedge h);

}  // namespace meshfit

#pragma once
//! \file
//! Loop subdivision (OpenMesh's uniform Loop subdivider), to make big meshes for the benchmarks.
//! Kept out of the library so that only the benchmarks depend on OpenMesh.

#include "meshfit/mesh/surface_mesh.h"

namespace meshfit {

//! The mesh after `iterations` rounds of Loop subdivision (each multiplies the face count by 4).
//! Boundaries are kept (boundary rules of the subdivider). Vertex and face order is OpenMesh's.
//! \pre iterations >= 0
//! \throw TopologyError if OpenMesh's result is not a valid manifold (should not happen).
SurfaceMesh loop_subdivide(const SurfaceMesh& mesh, int iterations);

}  // namespace meshfit

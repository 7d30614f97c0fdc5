#pragma once
// Internal to the layout module: the cut of the base mesh along a layout's curves, before faces
// are assigned to patches (validate_layout needs it even when the assignment fails).

#include <string>
#include <vector>

#include "meshfit/layout/patch_layout.h"
#include "meshfit/layout/cut_mesh.h"

namespace meshfit::detail {

//! The halfedge from u to v, invalid when there is none (no edge, or only v -> u).
Halfedge find_halfedge(const SurfaceMesh& mesh, Vertex u, Vertex v);

//! Why a point is not a point of the mesh ("is vertex 12 of a mesh with 10 vertices", ...), or "".
std::string point_problem(const SurfaceMesh& base, const SurfacePoint& p);

//! Why a curve's path cannot be handed to cut_mesh (an index out of range, a bad t), or "".
std::string path_problem(const SurfaceMesh& base, const std::vector<SurfacePoint>& path);

//! cut_mesh over every curve (dead ones as empty paths, so result.curves is indexed by curve id).
//! \throw TopologyError naming the curve when a path is broken.
CutResult cut_along_curves(const PatchLayout& layout);

//! "(x, y, z)" for messages.
std::string format_position(const Vec3& p);

}  // namespace meshfit::detail

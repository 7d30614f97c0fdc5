#pragma once
//! \file
//! Counts and measures of a mesh, as `meshfit info` prints them.

#include <vector>

#include "meshfit/mesh/surface_mesh.h"

namespace meshfit {

struct ComponentInfo {
  std::size_t vertices = 0, edges = 0, faces = 0, boundary_loops = 0;
  long euler_characteristic = 0;  //!< V - E + F
  int genus = 0;                  //!< (2 - boundary_loops - χ) / 2, orientable surfaces
};

struct MeshInfo {
  std::size_t vertices = 0, edges = 0, faces = 0, boundary_loops = 0;
  std::vector<ComponentInfo> components;
  Vec3 bbox_min = Vec3::Zero(), bbox_max = Vec3::Zero();
  double diagonal = 0;           //!< length of the bounding-box diagonal
  double mean_edge_length = 0;
};

MeshInfo compute_mesh_info(const SurfaceMesh& mesh);

}  // namespace meshfit

#pragma once
//! \file
//! The working mesh: a refined copy of the input on which tiles, curves and fit points live. It is
//! made by splitting edges at their midpoints and re-triangulating the faces they bound, so every
//! new vertex lies on an input edge (exactly on the input surface), no input vertex moves, and the
//! input's vertices keep their indices. Only edges longer than a given length are split, so a mesh
//! that is already fine enough is returned unchanged (and a dense scan is not inflated).

#include <cstddef>
#include <memory>
#include <vector>

#include "meshfit/mesh/surface_mesh.h"

namespace meshfit {

struct EdgeSplitResult {
  //! The refined mesh: the input's vertices first with their indices, then one vertex per split
  //! edge at (a + b) / 2, pass by pass, in edge order within a pass.
  SurfaceMesh mesh;
  //! Per face of `mesh`: the input face it lies in.
  std::vector<Face> face_origin;
  std::size_t split_edges = 0;  //!< new vertices
  int passes = 0;               //!< halving passes made
  bool stopped_at_max_faces = false;  //!< some edges are still longer than asked: the face budget was reached
};

//! Splits every edge longer than `max_length` at its midpoint, in passes, until none is longer or
//! the next pass would make more than `max_faces` faces. A face with one split edge becomes two
//! triangles, with two it becomes three (the quad left is cut along its shorter diagonal), with
//! three it becomes four. Each pass at least halves the longest edge, so a long thin triangle is cut
//! across its length into pieces no longer than `max_length`. Same topology (genus, boundary loops,
//! components) as the input. Deterministic. `max_length <= 0` or non-finite: no split.
EdgeSplitResult split_long_edges(const SurfaceMesh& mesh, double max_length, std::size_t max_faces);

//! The working mesh a segmentation uses and its relation to the input.
struct WorkingMesh {
  std::shared_ptr<const SurfaceMesh> mesh;  //!< the input itself when nothing was split
  std::vector<Face> face_origin;            //!< per face of `mesh`, the input face (empty when `mesh` is the input)
  std::size_t split_edges = 0;              //!< edges split to make it
  bool stopped_at_max_faces = false;        //!< as EdgeSplitResult
};

//! The working mesh for tiles of radius `tile_radius` (an absolute length): no edge longer than
//! `edge_fraction * tile_radius`, with at most max(`max_growth` x the input's faces, `min_budget`)
//! faces. `edge_fraction` or `tile_radius` zero: the input itself.
WorkingMesh make_working_mesh(std::shared_ptr<const SurfaceMesh> input, double tile_radius, double edge_fraction, double max_growth = 16,
                              std::size_t min_budget = 20000);

}  // namespace meshfit

#pragma once
//! \file
//! Local midpoint refinement (red-green): split chosen faces 1-to-4 at their edge midpoints and
//! close the refinement so the mesh stays conforming. New vertices are exact edge midpoints, so the
//! refined mesh has the same point set as the input (up to the rounding of (a+b)/2).

#include <span>
#include <vector>

#include "meshfit/mesh/surface_mesh.h"

namespace meshfit {

struct RefineResult {
  //! The refined mesh: the input's vertices keep their indices, one vertex per split edge is
  //! appended, at (a + b) / 2, in edge order.
  SurfaceMesh mesh;
  //! Per face of `mesh`: the input face it lies in. Faces of an input face are consecutive, in
  //! input face order.
  std::vector<Face> face_origin;
  std::size_t split_edges = 0;     //!< number of new vertices
  std::size_t red_faces = 0;       //!< input faces split 1-to-4
  std::size_t green_faces = 0;     //!< input faces bisected (exactly one split edge)
};

//! Splits every marked face 1-to-4 at its edge midpoints (red). To keep the mesh conforming, a face
//! with two or three split edges is split 1-to-4 too, until no face has exactly two, and a face with
//! exactly one split edge is bisected from that edge's midpoint to the opposite vertex (green).
//! Same topology (genus, boundary loops, components) as the input. Deterministic.
//! \pre marked_faces.size() == mesh.n_faces(); non-zero means marked
//! \throw InvalidInputError when the sizes differ.
RefineResult refine_faces(const SurfaceMesh& mesh, std::span<const char> marked_faces);

//! Per face, whether it lies within `rings` vertex rings of the given places (ring 0: the faces
//! themselves and the faces around the vertices). Invalid or out-of-range places are ignored.
std::vector<char> mark_faces_near(const SurfaceMesh& mesh, std::span<const Face> faces, std::span<const Vertex> vertices, int rings);

}  // namespace meshfit

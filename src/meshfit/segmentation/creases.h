#pragma once
//! \file
//! Sharp features: crease edges (the angle between the two faces' normals above a threshold) and the
//! corners a segmentation should have on them — where creases meet (three or more crease edges at a
//! vertex) or end (one), and along every crease line at a bounded spacing, so that the patch
//! boundaries between them can follow the crease instead of a smooth patch bending across it.

#include <vector>

#include "meshfit/mesh/surface_mesh.h"

namespace meshfit {

//! The crease edges of a mesh.
struct Creases {
  std::vector<char> is_crease;          //!< per edge
  std::vector<std::int32_t> degree;     //!< per vertex: crease edges at it
  std::size_t n_crease_edges = 0;
};

//! Every interior edge whose two faces' normals make an angle of more than `angle_degrees`
//! (degenerate faces, with no normal, make no crease).
//! \throw InvalidInputError when the angle is not in (0, 180).
Creases find_creases(const SurfaceMesh& mesh, double angle_degrees);

//! A corner asked for by a crease: a mesh vertex, and the face that is to be its tile's site.
struct CreaseCorner {
  Vertex vertex;
  Face face;
};

//! The corners on the creases: every vertex where creases meet (crease degree 3 or more, the
//! highest degree first), then where they end (degree 1), then, by farthest-point sampling along
//! the crease edges (distance along the crease lines), the crease vertex farthest from all corners
//! chosen so far until none is farther than `spacing` (a closed crease loop with no end gets its
//! highest-index vertex first). Crease lines (connected sets of crease edges) shorter than
//! `2 * min_separation` in all are ignored — on scanned or coarse meshes they are noise — and a
//! corner closer than `min_separation` (straight distance) to an earlier one is skipped, so that
//! the tiles around them keep room. Each corner's face is the face around its vertex with the
//! largest angle at the vertex that no earlier corner took; a vertex whose faces are all taken is
//! skipped. Deterministic.
//! \pre spacing > 0, min_separation >= 0
std::vector<CreaseCorner> crease_corners(const SurfaceMesh& mesh, const Creases& creases, double spacing, double min_separation = 0);

}  // namespace meshfit

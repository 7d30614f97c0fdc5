#pragma once
//! \file
//! An independent, global check of every invariant of a TilePartition (it does not reuse
//! grow_tiles' incremental bookkeeping, so it can catch its mistakes).

#include <string>
#include <vector>

#include "meshfit/mesh/surface_mesh.h"
#include "meshfit/segmentation/tile_partition.h"

namespace meshfit {

struct TileViolation {
  //! face_count, tile_id, site, empty_tile, disconnected, euler, boundary_loops, pinched_vertex,
  //! shared_chains, closed_chain, chain_branches, chain_end, more_than_four, few_tile_vertices,
  //! boundary_site, boundary_arcs
  std::string kind;
  std::string message;  //!< names the tile(s) and the face or vertex
  //! Where, for a caller that refines the mesh there: the vertex named (for vertex and chain
  //! violations), else the face of the tile's site; either may be invalid.
  Vertex vertex;
  Face face;
};

struct TileValidation {
  std::vector<TileViolation> violations;  //!< at most `max_reported` per kind are kept
  std::size_t n_violations = 0;           //!< all of them
  bool valid() const { return n_violations == 0; }
  //! One line per kept violation.
  std::string summary() const;
};

//! Checks: every face in exactly one tile (ids in range, one site per tile, in its own tile); each
//! tile edge-connected with V−E+F = 1, one boundary loop and no pinched vertex (a disk); two
//! adjacent tiles share exactly one connected chain of edges, not a closed loop, without branches,
//! ending at tile vertices; at most four tiles at a vertex; every tile has at least three tile
//! vertices; a tile touching the mesh boundary has its site on a face with a boundary vertex and
//! meets the boundary in exactly one arc (at least one edge, no lone vertex).
TileValidation validate_tiles(const SurfaceMesh& mesh, const TilePartition& partition, std::size_t max_reported = 20);

}  // namespace meshfit

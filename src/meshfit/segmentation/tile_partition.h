#pragma once
//! \file
//! TilePartition: the disk-topology tiles of paper §2.2 — a tile per face, a site (corner face) per
//! tile, and why each corner was added.

#include <cstdint>
#include <string>
#include <vector>

#include "meshfit/core/types.h"

namespace meshfit {

struct TileTag {};
using TileId = Id<TileTag>;

//! Why a corner (tile site) exists. The first two are inputs; the rest are added by grow_tiles.
enum class CornerReason {
  user,               //!< given by the user (paper §2.1)
  seed,               //!< a component without user corners gets one face picked by the seeded generator
  non_disk,           //!< adding this face (in growth order) would have made its tile stop being a disk
  boundary,           //!< the first face of the mesh boundary reached by a tile whose site is not on the boundary
  boundary_arcs,      //!< a tile met the mesh boundary in more than one arc (or at a lone vertex)
  shared_boundary,    //!< two adjacent tiles shared more than one boundary chain: site near the middle of one
  closed_chain,       //!< two tiles shared a boundary chain that is a closed loop (no end to put a tile vertex on)
  more_than_four,     //!< more than four tiles met at this mesh vertex: site on a face around it
  few_tile_vertices,  //!< a tile had fewer than three tile vertices on its boundary: site on its farthest boundary face
  crease,             //!< on a crease: where creases meet or end, or sampled along one (TileOptions::crease_angle)
  size,               //!< the face farthest from every site, while tiles were larger than TileOptions::max_tile_radius
};
inline constexpr int n_corner_reasons = 11;

//! Stable lowercase name ("non_disk") used in JSON and messages.
const char* corner_reason_name(CornerReason reason);

//! One corner of the partition: the site of one tile.
struct Corner {
  Face face;            //!< the site; the paper's corner point is this face's centroid
  CornerReason reason;  //!< why it was added
  int round = 0;        //!< growth round in which it was added (0: user, crease, seed and size corners)
  //! The mesh vertex the layout's corner should sit on (a crease corner's vertex, a user corner's
  //! face's vertex nearest the user's point; on `face`), when the tile owns it; invalid: the tile's
  //! vertex nearest the site's centroid.
  Vertex vertex;
};

//! The partition of every face of a mesh into tiles.
//! Invariants (see validate_tiles): `tile_of_face.size() == #F`; tile t's site is `corners[t].face`
//! and `tile_of_face[corners[t].face] == t`; every tile is an edge-connected topological disk; two
//! adjacent tiles share exactly one boundary chain, which runs between two tile vertices; at most
//! four tiles meet at a vertex; every tile has at least three tile vertices on its boundary; a tile
//! that touches the mesh boundary has its site on a face with a boundary vertex and meets the
//! boundary in one arc of at least one edge.
//! A *tile vertex* is a mesh vertex where three or four tiles meet, or a mesh-boundary vertex where
//! two tiles meet: the ends of the shared boundary chains, i.e. the rough layout's patches (§2.3).
struct TilePartition {
  std::vector<TileId> tile_of_face;  //!< #F
  std::vector<Corner> corners;       //!< #tiles, in the order they were added
  int rounds = 0;                    //!< growth rounds until every condition held
  std::size_t n_tiles() const { return corners.size(); }
  Face site(TileId t) const { return corners[t.index()].face; }
};

}  // namespace meshfit

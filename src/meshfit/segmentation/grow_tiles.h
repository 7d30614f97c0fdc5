#pragma once
//! \file
//! Disk-topology tiles (paper §2.2): grow tiles from corner faces over the dual graph, each face
//! going to its nearest site, and add corners until every tile is a disk and the tiles can be
//! dualised into triangle and quad patches (§2.3).

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "meshfit/core/error.h"
#include "meshfit/mesh/surface_mesh.h"
#include "meshfit/segmentation/tile_partition.h"

namespace meshfit {

//! How growth decides that a face would break its tile's disk topology.
enum class DiskTest {
  //! Exact: after adding face f the tile has V−E+F = 1 and every vertex of f sees the tile's faces
  //! around it as a single fan. O(valence) per face.
  exact,
  //! The paper's literal rule: the three vertices of f are already in the tile. It also fires on
  //! faces that fill a notch (join the tile across two edges), which leave the tile a disk, so it
  //! adds corners without need; kept for comparison.
  paper,
};

const char* disk_test_name(DiskTest test);

struct TileOptions {
  //! User corners (paper §2.1), e.g. from snap_corners. Each becomes a tile site, in this order.
  std::vector<Face> corner_faces;
  //! Optional, one per corner face: the vertex of that face the layout's corner should sit on
  //! (the one nearest the user's point; TilePartition::Corner::vertex), or invalid for the tile's
  //! vertex nearest the site's centroid. Empty: none given.
  std::vector<Vertex> corner_vertices;
  //! Seed of the generator that picks one face in each component without a user corner.
  std::uint64_t seed = 20240601;
  DiskTest disk_test = DiskTest::exact;
  //! Growth stops with a TopologyError after this many rounds (a round re-grows the changed tiles
  //! or checks the tile boundaries, then adds the corners that were found missing).
  int max_rounds = 500;
  //! ... or when the number of corners would exceed this (0: max(64, #F / 8)).
  std::size_t max_corners = 0;
  //! Crease corners (creases.h), after the user's: 0 for none, else the angle in degrees between
  //! two faces' normals above which their edge is a crease. Crease corners on a user corner's face
  //! are dropped; a component with crease corners gets no seed.
  double crease_angle = 0;
  //! Largest spacing of the crease corners along a crease, as a fraction of the bounding-box
  //! diagonal; 0: twice max_tile_radius (and when that is 0 too, only where creases meet or end).
  //! Crease corners keep a quarter of the spacing apart, and crease lines shorter than half the
  //! spacing are ignored (crease_corners' min_separation); with no spacing, 0.05 of the diagonal.
  double crease_spacing = 0;
  //! Tile size bound, by farthest-point sampling after the user, crease and seed corners: while a
  //! face is farther than this from every site (dual-graph distance, as a fraction of the
  //! bounding-box diagonal), the farthest face becomes a site (CornerReason::size). At most half of
  //! max_corners are used so. 0: no bound (only the corners the topology needs).
  double max_tile_radius = 0;
  //! ... and no size corner is added once there are #F / min_tile_faces tiles: finer tiles than the
  //! data supports (fewer mesh vertices per patch than control points) fit worse, not better. 0: no limit.
  double min_tile_faces = 0;
  //! Sites near the mesh boundary on faces with a boundary edge, and the faces of a tile that
  //! touches the boundary at a lone vertex given to the tiles of that vertex's faces with boundary
  //! edges (extra sites of theirs) or its corner moved off the boundary, instead of new corners
  //! there. For meshes whose holes are small and close together, where the paper's rules put
  //! ever more corners around one boundary vertex (segment_tiles turns it on when growth without
  //! it fails on a mesh with a boundary).
  bool boundary_fans = false;
  //! When set, called from the calling thread with the fraction in [0, 1] of the growth done,
  //! never decreasing, about every 1 % and last with 1 on success. The share of each phase is
  //! fixed (from its time on a 1.2M-face mesh): 0.3 for the dual graph and the first growth from
  //! the initial sites; 0.55 (when max_tile_radius > 0) for the size corners, within which the fraction is
  //! log(d0 / d) / log(d0 / radius) for d the distance of the farthest face from every site and d0
  //! its first value: the share of the work done when each new site claims ~d^2 of area and
  //! there are ~(d0 / d)^2 sites; the rest for the rounds, of which round 1 (every tile re-grown) takes 0.6 and
  //! each later round half of what is left, within a round the fraction of its tiles re-grown.
  //! It does not change the result.
  std::function<void(double)> progress{};
};

//! Which bound stopped tile growth.
enum class GrowthBound {
  //! A condition asked for a corner where every face is a site already: the tiles there are as
  //! small as the mesh allows (e.g. a handle a few faces thick). Finer faces there can help.
  no_free_face,
  rounds,   //!< TileOptions::max_rounds
  corners,  //!< TileOptions::max_corners
  //! Growth converged but the tiles fail validate_tiles somewhere (segment_tiles checks): the
  //! incremental checks missed a configuration the mesh is too coarse to resolve there.
  invalid_tiles,
};

const char* growth_bound_name(GrowthBound bound);

//! One place where a condition kept failing when growth stopped.
struct GrowthFailure {
  CornerReason condition;
  Face face;      //!< the face that was to become a corner, or (no free face) a face of the place; may be invalid
  Vertex vertex;  //!< the vertex where the condition fails (too many tiles, a chain's middle), may be invalid
};

//! Tile growth hit a bound. `what()` says which condition kept failing and where; `failures()`
//! lists every such place, so a caller can act on them (e.g. refine the mesh there).
class TileGrowthError : public TopologyError {
 public:
  TileGrowthError(const std::string& message, GrowthBound bound, std::vector<GrowthFailure> failures)
      : TopologyError(message), bound_(bound), failures_(std::move(failures)) {}
  GrowthBound bound() const noexcept { return bound_; }
  const std::vector<GrowthFailure>& failures() const noexcept { return failures_; }

 private:
  GrowthBound bound_;
  std::vector<GrowthFailure> failures_;
};

//! Partitions every face of the mesh into disk-topology tiles; each connected component is
//! partitioned on its own (at least one tile each). Deterministic: the same mesh and options give
//! the same partition.
//! \throw InvalidInputError when a corner face is out of range or given twice.
//! \throw TileGrowthError (a TopologyError) when a bound is hit; the message names the condition
//!        that kept failing and where (face or vertex index and position).
TilePartition grow_tiles(const SurfaceMesh& mesh, const TileOptions& options = {});

}  // namespace meshfit

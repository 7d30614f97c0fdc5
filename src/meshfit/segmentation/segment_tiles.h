#pragma once
//! \file
//! Disk-topology tiles on any mesh (paper §2.2): grow_tiles, and where the tiles are crowded —
//! a handle only a few faces thick leaves no face to put a needed corner on — refine the mesh
//! there (refine_faces: midpoint splits, same surface) and grow again.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "meshfit/mesh/surface_mesh.h"
#include "meshfit/segmentation/corners.h"
#include "meshfit/segmentation/grow_tiles.h"
#include "meshfit/segmentation/tile_partition.h"

namespace meshfit {

struct SegmentTilesOptions {
  //! Growth options; `tiles.corner_faces` must be empty (user corners are `corners`, so they can
  //! be snapped again on a refined mesh).
  TileOptions tiles;
  //! User corner points (paper §2.1), snapped with `snap` to the mesh that is partitioned.
  std::vector<CornerPoint> corners;
  SnapOptions snap;
  //! At most this many refinement passes; 0: never refine (grow_tiles' errors pass through).
  int max_refinements = 8;
  //! A pass refines the faces within this many vertex rings of each failing place.
  int refine_rings = 3;
  //! When set, called from the calling thread with the fraction in [0, 1] of the partition done,
  //! never decreasing, about every 1 % and last with 1 on success: the growth's progress
  //! (TileOptions::progress, which segment_tiles sets itself: `tiles.progress` is not called),
  //! and after a refinement pass the next growth's progress over what is left from where the
  //! failed one stopped. It does not change the result.
  std::function<void(double)> progress{};
};

struct TiledMesh {
  //! The mesh that was partitioned: the input itself when no refinement was needed, else a
  //! refined copy (input vertices first, same point set).
  std::shared_ptr<const SurfaceMesh> mesh;
  TilePartition tiles;                       //!< of `*mesh`
  std::vector<Face> face_origin;             //!< per face of `*mesh`: the input face it lies in (identity when not refined)
  int refinements = 0;                       //!< refinement passes done
  std::size_t refined_faces = 0;             //!< input faces that were split
  std::vector<std::string> refined_because;  //!< per pass: the growth failure that asked for it
  bool boundary_fans = false;                //!< grown with TileOptions::boundary_fans
};

//! The partition of `refined` (faces lying in the faces `origin` of the partitioned mesh, as
//! refine_faces gives) with every face in its parent's tile: the same tiles on a finer mesh, so
//! still valid (a face's children fill it). A site is the child of the old site whose centroid is
//! nearest the parent's among those with a boundary vertex when the parent has one; corner
//! vertices stay (refine_faces keeps the vertex indices).
TilePartition partition_on_refined(const TilePartition& tiles, const SurfaceMesh& parent, const SurfaceMesh& refined,
                                   const std::vector<Face>& origin);

//! Partitions the mesh into disk-topology tiles, refining it where growth runs out of faces.
//! A pass is triggered by a TileGrowthError whose bound is `no_free_face` or `corners` (both mean
//! tiles too small for the faces there); it refines the faces within `refine_rings` vertex rings of
//! every failing place 1-to-4 and grows again from scratch. Deterministic.
//! \pre mesh is not null
//! \throw InvalidInputError for `tiles.corner_faces` given, a corner point off the mesh, or two
//!        corner points on one face (as grow_tiles).
//! \throw TileGrowthError (a TopologyError) when growth fails after `max_refinements` passes, or
//!        for the `rounds` bound; the message says how many passes were done.
TiledMesh segment_tiles(std::shared_ptr<const SurfaceMesh> mesh, const SegmentTilesOptions& options = {});

}  // namespace meshfit

#pragma once
//! \file
//! The automatic segmentation of paper §2.1–2.3 in one call: tiles, then their dual layout. Where
//! the mesh is too coarse for either (tiles crowding a tiny handle or a small hole, a curve with no
//! room between its neighbours, a tile too thin to own a vertex), the faces around the named place
//! are refined by midpoint subdivision — which keeps the surface's point set exactly — and the
//! segmentation is run again: one recovery path, bounded by a number of passes. The input is tried
//! first with a few such passes; when it has no room, the segmentation starts over on the working
//! mesh (working_mesh.h: every edge longer than a fraction of the tile radius split, so each tile
//! has faces to grow over) and recovers there the same way with the full bounds.

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "meshfit/layout/rough_layout.h"
#include "meshfit/mesh/working_mesh.h"
#include "meshfit/segmentation/segment_tiles.h"

namespace meshfit {

struct SegmentLayoutOptions {
  SegmentTilesOptions tiles;
  RoughLayoutOptions layout;
  int max_layout_refinements = 8;  //!< refinement passes asked for by the layout (tiles have their own bound)
  int refine_rings = 2;            //!< vertex rings refined around each place the layout failed (one more per pass)
  //! The working mesh has no edge longer than this fraction of the tile radius
  //! (`tiles.tiles.max_tile_radius` x the bounding-box diagonal); 0, or no tile radius: the input.
  double working_edge = 1.0;
  //! The input is segmented first, with at most this many refinement passes each for the tiles
  //! and the layout; only when that fails is the working mesh made (so a mesh with room enough
  //! keeps its own result). Negative: straight to the working mesh.
  int input_refinements = 3;
  //! When set, called from the calling thread with the fraction in [0, 1] of the segmentation
  //! done, never decreasing during one call, about every 1 % and last with 1 on success (for
  //! progress displays; it does not change the result). A pass gives the tiles (segment_tiles'
  //! progress) 0.55 of what is left and the layout (build_rough_layout's) the rest; when the
  //! layout asks for a refinement pass, the next pass runs over what is left from where the failed
  //! one stopped. `tiles.progress` and `layout.progress` are not called: segment_layout sets them.
  std::function<void(double)> progress{};
};

struct SegmentedLayout {
  TiledMesh tiled;                           //!< the mesh partitioned (input, or refined) and its tiles; face_origin maps to the input
  std::size_t working_split_edges = 0;       //!< edges split to make the working mesh, before any recovery pass (0: on the input)
  std::string working_because;               //!< why the input itself was given up for the working mesh (empty: it was not, or not tried)
  RoughLayout rough;                         //!< the layout, on `*tiled.mesh`; its user_corners are the corner points snapped to it
  int layout_refinements = 0;                //!< passes asked for by the layout
  std::vector<std::string> refined_because;  //!< per such pass, the failure that asked for it
  //! Of those passes, the ones that split faces under the same tiles instead of growing them again
  //! (RoughLayoutError::split_faces); their refined_because lines end in "(split under the tiles)".
  int split_passes = 0;
  //! Not empty when the paper's rules failed on this mesh with a boundary and the tiles were grown
  //! with TileOptions::boundary_fans (tiled.boundary_fans): how the paper's rules failed.
  std::string boundary_fans_because;
  double tiles_seconds = 0, layout_seconds = 0;  //!< over all passes
};

//! The working mesh segment_layout starts from (before any refinement pass): `mesh` with every edge
//! longer than `options.working_edge` x the tile radius split (make_working_mesh); `mesh` itself when
//! no refinement pass is allowed (both bounds 0).
WorkingMesh working_mesh_for(std::shared_ptr<const SurfaceMesh> mesh, const SegmentLayoutOptions& options);

//! Reads a layout file made for `input`: on `input` itself when the file records its hash, else on
//! working_mesh_for(input, options) when the file records that mesh's hash (a layout that
//! `meshfit segment` made on the working mesh without a refinement pass).
//! \throw as load_layout (a layout of neither mesh is reported against `input`).
PatchLayout load_layout_for(const std::filesystem::path& path, std::shared_ptr<const SurfaceMesh> input, const SegmentLayoutOptions& options);

//! \throw TileGrowthError, RoughLayoutError when the bounds are hit (the message says where and
//!        how many refinement passes were made); InvalidInputError for bad corner points.
SegmentedLayout segment_layout(std::shared_ptr<const SurfaceMesh> mesh, const SegmentLayoutOptions& options = {});

}  // namespace meshfit

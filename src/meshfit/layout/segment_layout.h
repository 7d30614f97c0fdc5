#pragma once
//! \file
//! The automatic segmentation of paper §2.1–2.3 in one call: tiles, then their dual layout. Where
//! the mesh is too coarse for either (tiles crowding a tiny handle, a curve with no room between
//! its neighbours), the faces around the trouble are refined by midpoint subdivision — which keeps
//! the surface's point set exactly — and the segmentation is run again.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "meshfit/layout/rough_layout.h"
#include "meshfit/segmentation/segment_tiles.h"

namespace meshfit {

struct SegmentLayoutOptions {
  SegmentTilesOptions tiles;
  RoughLayoutOptions layout;
  int max_layout_refinements = 3;  //!< refinement passes asked for by the layout (tiles have their own bound)
  int refine_rings = 2;            //!< vertex rings refined around each place the layout failed
  //! When set, called from the calling thread with the fraction in [0, 1] of the segmentation
  //! done, never decreasing during one call, about every 1 % and last with 1 on success (for
  //! progress displays; it does not change the result). A pass gives the tiles (segment_tiles'
  //! progress) 0.55 of what is left and the layout (build_rough_layout's) the rest; when the
  //! layout asks for a refinement pass, the next pass runs over what is left from where the failed
  //! one stopped. `tiles.progress` and `layout.progress` are not called: segment_layout sets them.
  std::function<void(double)> progress{};
};

struct SegmentedLayout {
  TiledMesh tiled;                           //!< the mesh partitioned (input, or refined) and its tiles
  RoughLayout rough;                         //!< the layout, on `*tiled.mesh`; its user_corners are the corner points snapped to it
  int layout_refinements = 0;                //!< passes asked for by the layout
  std::vector<std::string> refined_because;  //!< per such pass, the failure that asked for it
  double tiles_seconds = 0, layout_seconds = 0;  //!< over all passes
};

//! \throw TileGrowthError, RoughLayoutError when the bounds are hit (the message says where and
//!        how many refinement passes were made); InvalidInputError for bad corner points.
SegmentedLayout segment_layout(std::shared_ptr<const SurfaceMesh> mesh, const SegmentLayoutOptions& options = {});

}  // namespace meshfit

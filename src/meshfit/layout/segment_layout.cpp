#include "meshfit/layout/segment_layout.h"

#include <chrono>

#include "meshfit/core/assert.h"
#include "meshfit/core/progress.h"
#include "meshfit/core/stopwatch.h"
#include "meshfit/mesh/refine.h"

namespace meshfit {

SegmentedLayout segment_layout(std::shared_ptr<const SurfaceMesh> mesh, const SegmentLayoutOptions& options) {
  MESHFIT_ENSURE(mesh != nullptr, "segment_layout: no mesh");
  SegmentedLayout result;
  std::shared_ptr<const SurfaceMesh> current = std::move(mesh);
  std::vector<Face> origin;  // per face of `current`, the input face; empty while `current` is the input
  const ProgressSpan progress(options.progress);
  SegmentTilesOptions tile_options = options.tiles;
  RoughLayoutOptions layout_options = options.layout;
  for (int pass = 0;; ++pass) {
    const ProgressSpan this_pass = progress.rest();
    tile_options.progress = this_pass.sub(0.0, 0.55).callback();
    layout_options.progress = this_pass.sub(0.55, 1.0).callback();
    auto t0 = std::chrono::steady_clock::now();
    result.tiled = segment_tiles(current, tile_options);
    result.tiles_seconds += seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    auto layout_time = [&] { result.layout_seconds += seconds_since(t0); };
    if (!origin.empty())
      for (Face& f : result.tiled.face_origin) f = origin[f.index()];
    try {
      result.rough = build_rough_layout(result.tiled.mesh, result.tiled.tiles, layout_options);
      for (const SnappedCorner& s : snap_corners(*result.tiled.mesh, options.tiles.corners, options.tiles.snap))
        result.rough.layout.user_corners.push_back(s.closest);
      layout_time();
      progress.report(1.0);
      return result;
    } catch (const RoughLayoutError& e) {
      layout_time();
      if (pass >= options.max_layout_refinements)
        throw RoughLayoutError(std::string(e.what()) + " (after " + std::to_string(pass) + " refinement passes for the layout)", e.faces(),
                               e.vertices());
      const SurfaceMesh& m = *result.tiled.mesh;
      const std::vector<char> marked = mark_faces_near(m, e.faces(), e.vertices(), options.refine_rings);
      RefineResult refined = refine_faces(m, marked);
      std::vector<Face> next_origin(refined.face_origin.size());
      for (std::size_t f = 0; f < next_origin.size(); ++f) next_origin[f] = result.tiled.face_origin[refined.face_origin[f].index()];
      origin = std::move(next_origin);
      current = std::make_shared<const SurfaceMesh>(std::move(refined.mesh));
      result.layout_refinements = pass + 1;
      result.refined_because.push_back(e.what());
    }
  }
}

}  // namespace meshfit

#include "meshfit/layout/segment_layout.h"

#include <chrono>
#include <exception>

#include "meshfit/core/assert.h"
#include "meshfit/core/json_file.h"
#include "meshfit/layout/layout_json.h"
#include "meshfit/mesh/mesh_hash.h"
#include "meshfit/core/progress.h"
#include "meshfit/core/stopwatch.h"
#include "meshfit/mesh/refine.h"
#include "meshfit/mesh/working_mesh.h"

namespace meshfit {

WorkingMesh working_mesh_for(std::shared_ptr<const SurfaceMesh> mesh, const SegmentLayoutOptions& options) {
  // No refinement allowed at all: no working mesh either.
  const bool never = options.tiles.max_refinements <= 0 && options.max_layout_refinements <= 0;
  const double tile_radius = never ? 0.0 : options.tiles.tiles.max_tile_radius * mesh->bounding_box().diagonal();
  return make_working_mesh(std::move(mesh), tile_radius, options.working_edge);
}

PatchLayout load_layout_for(const std::filesystem::path& path, std::shared_ptr<const SurfaceMesh> input, const SegmentLayoutOptions& options) {
  const nlohmann::json j = read_json_file(path, "layout file");
  const auto mesh = j.is_object() ? j.find("mesh") : j.end();
  if (mesh != j.end() && mesh->is_object() && mesh->contains("hash") && (*mesh)["hash"].is_string()) {
    const std::string want = (*mesh)["hash"].get<std::string>();
    if (want != mesh_hash(*input)) {
      WorkingMesh working = working_mesh_for(input, options);
      if (working.mesh != input && want == mesh_hash(*working.mesh)) return layout_from_json(j, std::move(working.mesh), path.string());
    }
  }
  return layout_from_json(j, std::move(input), path.string());
}

namespace {

//! Passes in a row that grow the tiles again for a failure that a split of faces under the same
//! tiles would mend (RoughLayoutError::split_faces) before the split is done instead. Most meshes
//! get fitting tiles by growing again once or twice; splitting from the first failure on makes some
//! of them fail (ChineseDragon-10kv: its curves then cannot be routed within the refinement bound).
constexpr int regrowths_before_split = 2;

//! Tiles and layout on `current` (whose faces lie in the input faces `origin`, empty when it is the
//! input), refining around each failing place: tile growth's passes up to
//! `options.tiles.max_refinements`, the layout's up to `options.max_layout_refinements`.
SegmentedLayout segment_on(std::shared_ptr<const SurfaceMesh> current, std::vector<Face> origin, const SegmentLayoutOptions& options,
                           const ProgressSpan& progress) {
  SegmentedLayout result;
  SegmentTilesOptions tile_options = options.tiles;
  RoughLayoutOptions layout_options = options.layout;
  bool grow = true;       // false after a refinement that keeps the tiles (each failure sets it)
  int split_streak = 0;   // consecutive passes that failed where a split under the tiles would do
  for (int pass = 0;; ++pass) {
    const ProgressSpan this_pass = progress.rest();
    tile_options.progress = this_pass.sub(0.0, 0.55).callback();
    layout_options.progress = this_pass.sub(0.55, 1.0).callback();
    auto t0 = std::chrono::steady_clock::now();
    if (grow) {
      result.tiled = segment_tiles(current, tile_options);
      if (!origin.empty())
        for (Face& f : result.tiled.face_origin) f = origin[f.index()];
    }
    result.tiles_seconds += seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    auto layout_time = [&] { result.layout_seconds += seconds_since(t0); };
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
                               e.vertices(), e.split_faces());
      const SurfaceMesh& m = *result.tiled.mesh;
      // The places are refined around, a place that fails again with one more ring per pass, and
      // the tiles grown again. Where that has not helped twice in a row and a split of some faces
      // is all the layout needs, they are split under the same tiles instead: around small holes
      // close together growing again gives other tiles with the same trouble, pass after pass.
      split_streak = e.split_faces().empty() ? 0 : split_streak + 1;
      grow = split_streak <= regrowths_before_split;
      const std::vector<char> marked = grow ? mark_faces_near(m, e.faces(), e.vertices(), options.refine_rings + pass)
                                            : mark_faces_near(m, e.split_faces(), {}, 0);
      RefineResult refined = refine_faces(m, marked);
      if (!grow) result.tiled.tiles = partition_on_refined(result.tiled.tiles, m, refined.mesh, refined.face_origin);
      std::vector<Face> next_origin(refined.face_origin.size());
      for (std::size_t f = 0; f < next_origin.size(); ++f) next_origin[f] = result.tiled.face_origin[refined.face_origin[f].index()];
      origin = std::move(next_origin);
      current = std::make_shared<const SurfaceMesh>(std::move(refined.mesh));
      if (!grow) {
        result.tiled.mesh = current;
        result.tiled.face_origin = origin;
      }
      result.layout_refinements = pass + 1;
      result.refined_because.push_back(std::string(e.what()) + (grow ? "" : " (split under the tiles)"));
      result.split_passes += !grow;
    }
  }
}

}  // namespace

namespace {

SegmentedLayout segment_layout_with(std::shared_ptr<const SurfaceMesh> mesh, const SegmentLayoutOptions& options, const ProgressSpan& progress) {
  WorkingMesh working = working_mesh_for(mesh, options);
  if (working.mesh == mesh) return segment_on(std::move(mesh), {}, options, progress);
  // The input first, with at most `input_refinements` local passes each: where it has room the
  // result is the input's own; else the working mesh, with the full bounds.
  std::string input_failure;
  if (options.input_refinements >= 0) {
    SegmentLayoutOptions on_input = options;
    on_input.tiles.max_refinements = std::min(options.tiles.max_refinements, options.input_refinements);
    on_input.max_layout_refinements = std::min(options.max_layout_refinements, options.input_refinements);
    try {
      SegmentedLayout result = segment_on(mesh, {}, on_input, progress.sub(0.0, 0.5));
      progress.report(1.0);
      return result;
    } catch (const TopologyError& e) {
      input_failure = e.what();
    }
  }
  SegmentedLayout result = segment_on(std::move(working.mesh), std::move(working.face_origin), options, progress.rest());
  result.working_split_edges = working.split_edges;
  result.working_because = std::move(input_failure);
  return result;
}

}  // namespace

SegmentedLayout segment_layout(std::shared_ptr<const SurfaceMesh> mesh, const SegmentLayoutOptions& options) {
  MESHFIT_ENSURE(mesh != nullptr, "segment_layout: no mesh");
  const ProgressSpan progress(options.progress);
  bool boundary = false;
  for (std::size_t v = 0; v < mesh->n_vertices() && !boundary; ++v) boundary = mesh->is_boundary(Vertex(v));
  if (!boundary || options.tiles.tiles.boundary_fans) return segment_layout_with(std::move(mesh), options, progress);
  // The paper's rules first: meshes they handle keep their layout. Where they fail on a mesh with
  // a boundary (holes small and close together, most often), the tiles are grown again from the
  // input with boundary fans (TileOptions::boundary_fans).
  std::exception_ptr first;
  std::string because;
  try {
    return segment_layout_with(mesh, options, progress);
  } catch (const TopologyError& e) {
    first = std::current_exception();
    because = e.what();
  }
  SegmentLayoutOptions fans = options;
  fans.tiles.tiles.boundary_fans = true;
  try {
    SegmentedLayout result = segment_layout_with(std::move(mesh), fans, progress.rest());
    result.boundary_fans_because = std::move(because);
    return result;
  } catch (const TopologyError&) {
    std::rethrow_exception(first);
  }
}

}  // namespace meshfit

#include "meshfit/segmentation/segment_tiles.h"

#include <algorithm>
#include <utility>

#include "meshfit/core/assert.h"
#include "meshfit/core/error.h"
#include "meshfit/core/progress.h"
#include "meshfit/mesh/refine.h"

namespace meshfit {
namespace {

//! The faces within `rings` vertex rings of the failing places.
std::vector<char> faces_near(const SurfaceMesh& mesh, const std::vector<GrowthFailure>& failures, int rings) {
  std::vector<Face> faces;
  std::vector<Vertex> vertices;
  for (const GrowthFailure& g : failures) {
    faces.push_back(g.face);
    vertices.push_back(g.vertex);
  }
  return mark_faces_near(mesh, faces, vertices, rings);
}

bool refinement_may_help(GrowthBound bound) { return bound == GrowthBound::no_free_face || bound == GrowthBound::corners; }

}  // namespace

TiledMesh segment_tiles(std::shared_ptr<const SurfaceMesh> mesh, const SegmentTilesOptions& options) {
  MESHFIT_ENSURE(mesh != nullptr, "segment_tiles: no mesh");
  if (!options.tiles.corner_faces.empty() || !options.tiles.corner_vertices.empty())
    throw InvalidInputError("segment_tiles takes user corners as points (SegmentTilesOptions::corners), not as faces");

  TiledMesh result;
  result.mesh = std::move(mesh);
  const std::size_t n_input_faces = result.mesh->n_faces();
  result.face_origin.resize(n_input_faces);
  for (std::size_t f = 0; f < n_input_faces; ++f) result.face_origin[f] = Face(f);

  const ProgressSpan progress(options.progress);
  for (;;) {
    TileOptions tile_options = options.tiles;
    tile_options.progress = progress.rest().callback();
    if (!options.corners.empty())
      for (const SnappedCorner& s : snap_corners(*result.mesh, options.corners, options.snap)) {
        tile_options.corner_faces.push_back(s.face);
        tile_options.corner_vertices.push_back(nearest_vertex_of_face(*result.mesh, s.face, s.closest));
      }
    try {
      result.tiles = grow_tiles(*result.mesh, tile_options);
      progress.report(1.0);
      break;
    } catch (const TileGrowthError& e) {
      if (!refinement_may_help(e.bound()) || result.refinements >= options.max_refinements) {
        if (result.refinements == 0) throw;
        throw TileGrowthError(std::string(e.what()) + " (after " + std::to_string(result.refinements) + " refinement passes, " +
                                  std::to_string(result.mesh->n_faces()) + " faces)",
                              e.bound(), e.failures());
      }
      // Refine around every failing place and grow again on the finer mesh.
      const std::vector<char> marked = faces_near(*result.mesh, e.failures(), options.refine_rings);
      RefineResult refined = refine_faces(*result.mesh, marked);
      for (Face& f : refined.face_origin) f = result.face_origin[f.index()];
      result.face_origin = std::move(refined.face_origin);
      result.mesh = std::make_shared<const SurfaceMesh>(std::move(refined.mesh));
      result.refined_because.push_back(e.what());
      ++result.refinements;
    }
  }

  if (result.refinements > 0) {
    std::vector<std::uint32_t> children(n_input_faces, 0);
    for (const Face f : result.face_origin) ++children[f.index()];
    result.refined_faces = static_cast<std::size_t>(std::count_if(children.begin(), children.end(), [](std::uint32_t c) { return c > 1; }));
  }
  return result;
}

}  // namespace meshfit

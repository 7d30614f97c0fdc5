#include "meshfit/segmentation/segment_tiles.h"

#include <algorithm>
#include <utility>

#include "meshfit/core/assert.h"
#include "meshfit/core/error.h"
#include "meshfit/mesh/refine.h"

namespace meshfit {
namespace {

//! Marks the faces within `rings` vertex rings of the failing places (ring 0: the failing face and
//! the faces around the failing vertex).
std::vector<char> faces_near(const SurfaceMesh& mesh, const std::vector<GrowthFailure>& failures, int rings) {
  std::vector<char> marked(mesh.n_faces(), 0);
  std::vector<char> seen_vertex(mesh.n_vertices(), 0);
  std::vector<std::int32_t> front;
  auto mark = [&](Face f) {
    if (!f.valid() || f.index() >= mesh.n_faces() || marked[f.index()]) return;
    marked[f.index()] = 1;
    front.push_back(f.value());
  };
  auto mark_around = [&](Vertex v) {
    if (!v.valid() || v.index() >= mesh.n_vertices() || seen_vertex[v.index()]) return;
    seen_vertex[v.index()] = 1;
    mesh.for_each_outgoing(v, [&](Halfedge h) { mark(mesh.face(h)); });
  };
  for (const GrowthFailure& g : failures) {
    mark(g.face);
    mark_around(g.vertex);
  }
  for (int ring = 0; ring < rings; ++ring) {
    std::vector<std::int32_t> current;
    current.swap(front);
    for (const std::int32_t f : current)
      for (const Vertex v : mesh.vertices(Face(f))) mark_around(v);
  }
  return marked;
}

bool refinement_may_help(GrowthBound bound) { return bound == GrowthBound::no_free_face || bound == GrowthBound::corners; }

}  // namespace

TiledMesh segment_tiles(std::shared_ptr<const SurfaceMesh> mesh, const SegmentTilesOptions& options) {
  MESHFIT_ENSURE(mesh != nullptr, "segment_tiles: no mesh");
  if (!options.tiles.corner_faces.empty())
    throw InvalidInputError("segment_tiles takes user corners as points (SegmentTilesOptions::corners), not as faces");

  TiledMesh result;
  result.mesh = std::move(mesh);
  const std::size_t n_input_faces = result.mesh->n_faces();
  result.face_origin.resize(n_input_faces);
  for (std::size_t f = 0; f < n_input_faces; ++f) result.face_origin[f] = Face(f);

  for (;;) {
    TileOptions tile_options = options.tiles;
    if (!options.corners.empty())
      for (const SnappedCorner& s : snap_corners(*result.mesh, options.corners, options.snap)) tile_options.corner_faces.push_back(s.face);
    try {
      result.tiles = grow_tiles(*result.mesh, tile_options);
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

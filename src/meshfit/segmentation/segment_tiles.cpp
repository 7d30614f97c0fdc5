#include "meshfit/segmentation/segment_tiles.h"

#include <algorithm>
#include <limits>
#include <utility>

#include "meshfit/core/assert.h"
#include "meshfit/core/error.h"
#include "meshfit/core/progress.h"
#include "meshfit/mesh/refine.h"
#include "meshfit/segmentation/validate_tiles.h"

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

//! Whether finer faces around the failing places can let growth succeed. Under the paper's disk
//! test the corner bound is not a lack of room: that test fires on notch faces at any resolution,
//! so its corners grow with the faces and refining only makes each pass larger and slower.
bool refinement_may_help(GrowthBound bound, DiskTest test) {
  if (bound == GrowthBound::corners) return test != DiskTest::paper;
  return bound == GrowthBound::no_free_face || bound == GrowthBound::invalid_tiles;
}

//! The growth condition a validate_tiles violation kind stands for.
CornerReason reason_of(const std::string& kind) {
  if (kind == "boundary_arcs" || kind == "boundary_site") return CornerReason::boundary_arcs;
  if (kind == "more_than_four") return CornerReason::more_than_four;
  if (kind == "few_tile_vertices") return CornerReason::few_tile_vertices;
  if (kind == "shared_chains") return CornerReason::shared_boundary;
  if (kind == "closed_chain") return CornerReason::closed_chain;
  return CornerReason::non_disk;
}

//! Growth converged to tiles that validate_tiles rejects: the same error as a growth failure, with
//! the places of the violations.
void throw_if_invalid(const SurfaceMesh& mesh, const TilePartition& tiles) {
  const TileValidation validation = validate_tiles(mesh, tiles);
  if (validation.valid()) return;
  std::vector<GrowthFailure> failures;
  for (const TileViolation& v : validation.violations) failures.push_back({reason_of(v.kind), v.face, v.vertex});
  std::string first = validation.violations.front().kind + ": " + validation.violations.front().message;
  throw TileGrowthError("the tiles break their invariants (" + std::to_string(validation.n_violations) + " violations, first: " + first + ")",
                        GrowthBound::invalid_tiles, std::move(failures));
}

}  // namespace

TilePartition partition_on_refined(const TilePartition& tiles, const SurfaceMesh& parent, const SurfaceMesh& refined,
                                   const std::vector<Face>& origin) {
  MESHFIT_ENSURE(origin.size() == refined.n_faces() && tiles.tile_of_face.size() == parent.n_faces(),
                 "partition_on_refined: the sizes of the meshes and the partition differ");
  TilePartition out;
  out.rounds = tiles.rounds;
  out.corners = tiles.corners;
  out.tile_of_face.resize(refined.n_faces());
  auto has_boundary_vertex = [](const SurfaceMesh& m, Face f) {
    for (const Vertex v : m.vertices(f))
      if (m.is_boundary(v)) return true;
    return false;
  };
  std::vector<double> best(tiles.n_tiles(), std::numeric_limits<double>::infinity());
  std::vector<char> on_boundary(tiles.n_tiles(), 0);
  for (std::size_t t = 0; t < tiles.n_tiles(); ++t) on_boundary[t] = has_boundary_vertex(parent, tiles.corners[t].face);
  for (std::size_t f = 0; f < refined.n_faces(); ++f) {
    const Face from = origin[f];
    const TileId t = tiles.tile_of_face[from.index()];
    out.tile_of_face[f] = t;
    if (tiles.corners[t.index()].face != from) continue;
    if (on_boundary[t.index()] && !has_boundary_vertex(refined, Face(f))) continue;
    const double d = (refined.centroid(Face(f)) - parent.centroid(from)).squaredNorm();
    if (d < best[t.index()]) {
      best[t.index()] = d;
      out.corners[t.index()].face = Face(f);
    }
  }
  return out;
}

TiledMesh segment_tiles(std::shared_ptr<const SurfaceMesh> mesh, const SegmentTilesOptions& options) {
  MESHFIT_ENSURE(mesh != nullptr, "segment_tiles: no mesh");
  if (!options.tiles.corner_faces.empty() || !options.tiles.corner_vertices.empty())
    throw InvalidInputError("segment_tiles takes user corners as points (SegmentTilesOptions::corners), not as faces");

  TiledMesh result;
  result.mesh = std::move(mesh);
  result.boundary_fans = options.tiles.boundary_fans;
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
      throw_if_invalid(*result.mesh, result.tiles);
      progress.report(1.0);
      break;
    } catch (const TileGrowthError& e) {
      if (!refinement_may_help(e.bound(), options.tiles.disk_test) || result.refinements >= options.max_refinements) {
        if (result.refinements == 0) throw;
        throw TileGrowthError(std::string(e.what()) + " (after " + std::to_string(result.refinements) + " refinement passes, " +
                                  std::to_string(result.mesh->n_faces()) + " faces)",
                              e.bound(), e.failures());
      }
      // Refine around every failing place and grow again on the finer mesh.
      // A place that fails again gets a wider neighbourhood: one more ring per pass.
      const std::vector<char> marked = faces_near(*result.mesh, e.failures(), options.refine_rings + result.refinements);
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

#pragma once
//! \file
//! The rough segmentation of paper §2.3: the dual of the disk tiles. Every vertex where three or
//! four tiles meet becomes a triangle or quad patch whose corners are those tiles' sites, moved to
//! a mesh vertex; adjacent tiles' corners are joined by a curve routed inside the two tiles across
//! their shared boundary and smoothed by plane intersection (Fig. 2).
//!
//! Routing: a chain reaching the mesh boundary gives the boundary arc between the two corners; any
//! other curve is two radii, corner -> the middle of the shared chain -> corner, each inside its
//! own tile: shortest paths (A*) in the graph of mesh vertices and edge midpoints that avoid every
//! curve placed before, or, in a tile where that gets stuck, straight segments in the tile's Tutte
//! embedding (which cannot meet). Curves that still cannot be placed are routed whole, with
//! rip-up and reroute. Smoothing keeps every curve inside the two patches it separates.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "meshfit/core/error.h"
#include "meshfit/layout/patch_layout.h"
#include "meshfit/segmentation/tile_partition.h"

namespace meshfit {

struct RoughLayoutOptions {
  //! Replace each interior curve by the plane through its ends and middle vertex (Fig. 2).
  bool smooth = true;
  //! A plane curve longer than this many times the path it replaces is not taken.
  double max_length_ratio = 1.2;
  //! When set, called from the calling thread with the fraction in [0, 1] of the layout built,
  //! never decreasing, about every 1 % and last with 1 on success. Fixed shares (from their times
  //! on a 1.2M-face mesh): 0.1 for the chains and corners; 0.35 for routing (the tiles whose radii
  //! were searched, then the curves routed whole, as a fraction of those to route) and the
  //! patches; 0.55 for smoothing: the cut (0.33, reported when done), then the curves smoothed.
  //! Without smoothing, that share is reported as one jump.
  //! It does not change the result.
  std::function<void(double)> progress{};
};

struct RoughLayoutReport {
  std::size_t triangles = 0, quads = 0, curves = 0;
  std::size_t embedded_tiles = 0;       //!< tiles whose radii needed the Tutte embedding
  std::size_t routed_by_search = 0;     //!< interior curves not made of two radii but routed as a whole
  std::size_t smoothed = 0;             //!< interior curves replaced by their plane curve
  std::vector<CurveId> smoothed_curves; //!< which ones
  std::vector<double> length_ratios;    //!< per smoothed curve: its length over the path it replaced
  std::size_t smoothing_fallbacks = 0;  //!< interior curves that kept their shortest path
  std::vector<std::string> fallback_reasons;  //!< one line per fallback ("curve 7: the plane leaves ...")
};

struct RoughLayout {
  PatchLayout layout;
  std::vector<CornerId> corner_of_tile;  //!< per tile, its corner
  RoughLayoutReport report;
};

//! The layout could not be built because the mesh is too coarse somewhere (a tile with no vertex for
//! its corner, a curve with no room left); `faces()` and `vertices()` say where, so a caller can
//! refine the mesh there and try again (see segment_layout).
class RoughLayoutError : public TopologyError {
 public:
  RoughLayoutError(const std::string& message, std::vector<Face> faces, std::vector<Vertex> vertices, std::vector<Face> split_faces = {})
      : TopologyError(message), faces_(std::move(faces)), vertices_(std::move(vertices)), split_faces_(std::move(split_faces)) {}
  //! The failing places, to refine around before the tiles are grown again.
  const std::vector<Face>& faces() const { return faces_; }
  const std::vector<Vertex>& vertices() const { return vertices_; }
  //! Faces whose midpoint split under the same tiles (partition_on_refined) gives the layout the
  //! room it lacked: the mesh-boundary faces of tiles with no boundary vertex of their own.
  //! Empty when the failure needs other tiles.
  const std::vector<Face>& split_faces() const { return split_faces_; }

 private:
  std::vector<Face> faces_;
  std::vector<Vertex> vertices_;
  std::vector<Face> split_faces_;
};

//! Builds the dual layout of a valid tile partition (see validate_tiles).
//! \throw RoughLayoutError when a curve cannot be routed without touching another one, or a tile has
//!        no vertex of its own for its corner; the message names the tiles and where. A tile on the
//!        mesh boundary whose arc there is a single edge owns no boundary vertex: its boundary
//!        faces are the error's split_faces.
RoughLayout build_rough_layout(std::shared_ptr<const SurfaceMesh> mesh, const TilePartition& tiles,
                               const RoughLayoutOptions& options = {});

}  // namespace meshfit

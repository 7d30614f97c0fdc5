#pragma once
//! \file
//! The dual graph of a SurfaceMesh (one node per face, faces sharing an edge joined, cost = distance
//! between their centroids, paper §2.2) and a multi-source Dijkstra on it that can take more sources
//! later and then only touches the faces that get closer.

#include <cstdint>
#include <span>
#include <vector>

#include "meshfit/mesh/surface_mesh.h"

namespace meshfit {

//! Flat adjacency: the neighbour of face f across its i-th edge is `neighbors[3*f+i]`
//! (-1 on the mesh boundary), at cost `costs[3*f+i]` (distance between the two centroids).
struct DualGraph {
  std::vector<std::int32_t> neighbors;  //!< 3·#F
  std::vector<double> costs;            //!< 3·#F
  std::size_t n_faces() const { return neighbors.size() / 3; }
};

DualGraph build_dual_graph(const SurfaceMesh& mesh);

//! Multi-source shortest paths on a DualGraph. Every face gets the key (distance, source face) that
//! is lexicographically smallest over all sources: ties in distance go to the source with the
//! smaller face index. The result depends only on the set of sources, not on the order they were
//! added in or the order the queue pops equal keys, so incremental updates give exactly what a run
//! from scratch would.
class MultiSourceDijkstra {
 public:
  explicit MultiSourceDijkstra(const DualGraph& graph);

  //! Makes `sources` sources (distance 0) and updates every face that is now closer to one of them.
  //! Appends to `changed_sources` each earlier source that lost faces (once each, in no fixed order).
  //! Work is proportional to the faces that change (times log).
  //! \pre every face in `sources` is not yet a source.
  void add_sources(std::span<const std::int32_t> sources, std::vector<std::int32_t>& changed_sources);

  //! Makes `sources` faces like any other again: the faces of their cells go to the nearest
  //! remaining sources. Appends to `changed_sources` each source that gained faces (once each, in
  //! no fixed order). Work is proportional to the faces that change (times log).
  //! \pre every face in `sources` is a source.
  void remove_sources(std::span<const std::int32_t> sources, std::vector<std::int32_t>& changed_sources);

  //! Distance from face f to its source (infinity when no source reaches it).
  double distance(std::int32_t f) const { return dist_[static_cast<std::size_t>(f)]; }
  //! The source face nearest to f, -1 when none reaches it.
  std::int32_t source(std::int32_t f) const { return source_[static_cast<std::size_t>(f)]; }
  std::span<const double> distances() const { return dist_; }
  std::span<const std::int32_t> sources() const { return source_; }

 private:
  struct Entry {
    double dist;
    std::int32_t source;
    std::int32_t face;
  };
  void note_change(std::int32_t source, std::vector<std::int32_t>& changed_sources);
  void propagate(std::vector<std::int32_t>& changed_sources);

  const DualGraph* graph_;
  std::vector<double> dist_;
  std::vector<std::int32_t> source_;
  std::vector<std::uint8_t> lost_flag_;  // per face (as a source): already in changed_sources this call
  std::vector<Entry> heap_;
};

}  // namespace meshfit

#include "meshfit/segmentation/dual_graph.h"

#include <algorithm>
#include <limits>

#include "meshfit/core/assert.h"

namespace meshfit {

DualGraph build_dual_graph(const SurfaceMesh& mesh) {
  const std::size_t nf = mesh.n_faces();
  std::vector<Vec3> centroid(nf);
  for (std::size_t f = 0; f < nf; ++f) centroid[f] = mesh.centroid(Face(f));
  DualGraph g;
  g.neighbors.resize(3 * nf);
  g.costs.resize(3 * nf);
  for (std::size_t f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i) {
      const Face n = mesh.adjacent_face(Face(f), i);
      const std::size_t k = 3 * f + static_cast<std::size_t>(i);
      g.neighbors[k] = n.value();
      g.costs[k] = n.valid() ? (centroid[f] - centroid[n.index()]).norm() : 0.0;
    }
  return g;
}

MultiSourceDijkstra::MultiSourceDijkstra(const DualGraph& graph)
    : graph_(&graph),
      dist_(graph.n_faces(), std::numeric_limits<double>::infinity()),
      source_(graph.n_faces(), -1),
      lost_flag_(graph.n_faces(), 0) {}

namespace {
// Min-heap order on (dist, source); face only makes the order total.
struct Later {
  template <class E>
  bool operator()(const E& a, const E& b) const {
    if (a.dist != b.dist) return a.dist > b.dist;
    if (a.source != b.source) return a.source > b.source;
    return a.face > b.face;
  }
};
}  // namespace

void MultiSourceDijkstra::add_sources(std::span<const std::int32_t> sources, std::vector<std::int32_t>& changed_sources) {
  const std::size_t first_changed = changed_sources.size();
  heap_.clear();
  auto note_loss = [&](std::int32_t old_source) {
    if (old_source < 0) return;
    auto& flag = lost_flag_[static_cast<std::size_t>(old_source)];
    if (!flag) {
      flag = 1;
      changed_sources.push_back(old_source);
    }
  };
  for (const std::int32_t s : sources) {
    MESHFIT_ENSURE(s >= 0 && static_cast<std::size_t>(s) < dist_.size(), "source face " << s << " out of range");
    const auto su = static_cast<std::size_t>(s);
    MESHFIT_ENSURE(source_[su] != s, "face " << s << " is already a source");
    note_loss(source_[su]);
    dist_[su] = 0.0;
    source_[su] = s;
    heap_.push_back({0.0, s, s});
  }
  std::make_heap(heap_.begin(), heap_.end(), Later{});
  const auto& nbr = graph_->neighbors;
  const auto& cost = graph_->costs;
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), Later{});
    const Entry e = heap_.back();
    heap_.pop_back();
    const auto fu = static_cast<std::size_t>(e.face);
    if (e.dist != dist_[fu] || e.source != source_[fu]) continue;  // stale entry
    for (std::size_t k = 3 * fu; k < 3 * fu + 3; ++k) {
      const std::int32_t g = nbr[k];
      if (g < 0) continue;
      const auto gu = static_cast<std::size_t>(g);
      const double d = e.dist + cost[k];
      if (d < dist_[gu] || (d == dist_[gu] && e.source < source_[gu])) {
        if (source_[gu] != e.source) note_loss(source_[gu]);
        dist_[gu] = d;
        source_[gu] = e.source;
        heap_.push_back({d, e.source, g});
        std::push_heap(heap_.begin(), heap_.end(), Later{});
      }
    }
  }
  for (std::size_t i = first_changed; i < changed_sources.size(); ++i)
    lost_flag_[static_cast<std::size_t>(changed_sources[i])] = 0;
}

}  // namespace meshfit

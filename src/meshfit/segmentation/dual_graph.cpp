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

void MultiSourceDijkstra::note_change(std::int32_t source, std::vector<std::int32_t>& changed_sources) {
  if (source < 0) return;
  auto& flag = lost_flag_[static_cast<std::size_t>(source)];
  if (!flag) {
    flag = 1;
    changed_sources.push_back(source);
  }
}

// Dijkstra from the entries in heap_ (a heap): a face takes the nearer source, on equal distance
// the smaller one. Every source that loses a face is noted.
void MultiSourceDijkstra::propagate(std::vector<std::int32_t>& changed_sources) {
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
        if (source_[gu] != e.source) note_change(source_[gu], changed_sources);
        dist_[gu] = d;
        source_[gu] = e.source;
        heap_.push_back({d, e.source, g});
        std::push_heap(heap_.begin(), heap_.end(), Later{});
      }
    }
  }
}

void MultiSourceDijkstra::remove_sources(std::span<const std::int32_t> sources, std::vector<std::int32_t>& changed_sources) {
  const std::size_t first_changed = changed_sources.size();
  const auto& nbr = graph_->neighbors;
  const auto& cost = graph_->costs;
  // The cells of the removed sources (each connected: its faces' shortest paths stay inside it).
  std::vector<std::int32_t> cell;
  for (const std::int32_t s : sources) {
    MESHFIT_ENSURE(s >= 0 && static_cast<std::size_t>(s) < dist_.size() && source_[static_cast<std::size_t>(s)] == s,
                   "face " << s << " is not a source");
    const std::size_t begin = cell.size();
    cell.push_back(s);
    source_[static_cast<std::size_t>(s)] = -2;  // visited
    for (std::size_t i = begin; i < cell.size(); ++i) {
      const auto fu = static_cast<std::size_t>(cell[i]);
      for (std::size_t k = 3 * fu; k < 3 * fu + 3; ++k) {
        const std::int32_t g = nbr[k];
        if (g >= 0 && source_[static_cast<std::size_t>(g)] == s) {
          source_[static_cast<std::size_t>(g)] = -2;
          cell.push_back(g);
        }
      }
    }
  }
  for (const std::int32_t f : cell) {
    dist_[static_cast<std::size_t>(f)] = std::numeric_limits<double>::infinity();
    source_[static_cast<std::size_t>(f)] = -1;
  }
  // The faces around the cells offer their distances into them.
  heap_.clear();
  for (const std::int32_t f : cell) {
    const auto fu = static_cast<std::size_t>(f);
    for (std::size_t k = 3 * fu; k < 3 * fu + 3; ++k) {
      const std::int32_t g = nbr[k];
      if (g < 0 || source_[static_cast<std::size_t>(g)] < 0) continue;
      const auto gu = static_cast<std::size_t>(g);
      const double d = dist_[gu] + cost[k];
      if (d < dist_[fu] || (d == dist_[fu] && source_[gu] < source_[fu])) {
        dist_[fu] = d;
        source_[fu] = source_[gu];
      }
    }
    if (source_[fu] >= 0) {
      note_change(source_[fu], changed_sources);
      heap_.push_back({dist_[fu], source_[fu], f});
    }
  }
  std::make_heap(heap_.begin(), heap_.end(), Later{});
  propagate(changed_sources);
  for (std::size_t i = first_changed; i < changed_sources.size(); ++i)
    lost_flag_[static_cast<std::size_t>(changed_sources[i])] = 0;
}

void MultiSourceDijkstra::add_sources(std::span<const std::int32_t> sources, std::vector<std::int32_t>& changed_sources) {
  const std::size_t first_changed = changed_sources.size();
  heap_.clear();
  for (const std::int32_t s : sources) {
    MESHFIT_ENSURE(s >= 0 && static_cast<std::size_t>(s) < dist_.size(), "source face " << s << " out of range");
    const auto su = static_cast<std::size_t>(s);
    MESHFIT_ENSURE(source_[su] != s, "face " << s << " is already a source");
    note_change(source_[su], changed_sources);
    dist_[su] = 0.0;
    source_[su] = s;
    heap_.push_back({0.0, s, s});
  }
  std::make_heap(heap_.begin(), heap_.end(), Later{});
  propagate(changed_sources);
  for (std::size_t i = first_changed; i < changed_sources.size(); ++i)
    lost_flag_[static_cast<std::size_t>(changed_sources[i])] = 0;
}

}  // namespace meshfit

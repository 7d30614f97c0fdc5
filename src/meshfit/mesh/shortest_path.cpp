#include "meshfit/mesh/shortest_path.h"

#include <cmath>
#include <limits>
#include <queue>

namespace meshfit {

std::vector<Vertex> shortest_edge_path(const SurfaceMesh& mesh, Vertex from, Vertex to, const EdgePathOptions& options) {
  // Only the vertices the search reaches are touched, but the arrays are sized for the mesh:
  // callers that route many short paths on a big mesh should restrict `allowed` tightly.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(mesh.n_vertices(), inf);
  std::vector<std::int32_t> parent(mesh.n_vertices(), -1);
  using Item = std::pair<double, std::int32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  dist[from.index()] = 0;
  queue.emplace(0.0, from.value());
  auto relax = [&](Vertex u, Vertex v, Halfedge h) {
    if (options.allowed && !options.allowed(h)) return;
    const double d = dist[u.index()] + (mesh.position(v) - mesh.position(u)).norm();
    if (d < dist[v.index()] || (d == dist[v.index()] && u.value() < parent[v.index()])) {
      dist[v.index()] = d;
      parent[v.index()] = u.value();
      queue.emplace(d, v.value());
    }
  };
  while (!queue.empty()) {
    const auto [d, ui] = queue.top();
    queue.pop();
    const Vertex u(ui);
    if (d > dist[u.index()]) continue;
    if (u == to) break;
    // Every neighbour of u: the ends of its outgoing halfedges, plus, on the boundary, the start of
    // the halfedge coming in along the boundary (which is not the opposite of any outgoing one).
    mesh.for_each_outgoing(u, [&](Halfedge h) {
      relax(u, mesh.to_vertex(h), h);
      if (mesh.is_boundary(mesh.prev(h))) relax(u, mesh.from_vertex(mesh.prev(h)), mesh.prev(h));
    });
  }
  if (!std::isfinite(dist[to.index()])) return {};
  std::vector<Vertex> path;
  for (std::int32_t v = to.value(); v >= 0; v = parent[static_cast<std::size_t>(v)]) {
    path.push_back(Vertex(v));
    if (Vertex(v) == from) break;
  }
  return {path.rbegin(), path.rend()};
}

}  // namespace meshfit

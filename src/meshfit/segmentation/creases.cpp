#include "meshfit/segmentation/creases.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>

#include "meshfit/core/assert.h"
#include "meshfit/core/error.h"

namespace meshfit {

Creases find_creases(const SurfaceMesh& mesh, double angle_degrees) {
  if (!(angle_degrees > 0 && angle_degrees < 180))
    throw InvalidInputError("crease angle " + std::to_string(angle_degrees) + " is not between 0 and 180 degrees");
  const double cos_limit = std::cos(angle_degrees * 3.14159265358979323846 / 180);
  Creases c;
  c.is_crease.assign(mesh.n_edges(), 0);
  c.degree.assign(mesh.n_vertices(), 0);
  for (std::size_t e = 0; e < mesh.n_edges(); ++e) {
    const Halfedge h = mesh.halfedge(Edge(e));
    if (mesh.is_boundary(h)) continue;
    const Vec3 a = mesh.face_normal(mesh.face(h)), b = mesh.face_normal(mesh.face(mesh.opposite(h)));
    if (a.squaredNorm() == 0 || b.squaredNorm() == 0 || a.dot(b) >= cos_limit) continue;
    c.is_crease[e] = 1;
    ++c.n_crease_edges;
    ++c.degree[mesh.from_vertex(h).index()];
    ++c.degree[mesh.to_vertex(h).index()];
  }
  return c;
}

namespace {

//! The angle of face h's corner at h's start vertex.
double corner_angle(const SurfaceMesh& mesh, Halfedge h) {
  const Vec3 p = mesh.position(mesh.from_vertex(h));
  const Vec3 a = mesh.position(mesh.to_vertex(h)) - p, b = mesh.position(mesh.from_vertex(mesh.prev(h))) - p;
  const double na = a.norm(), nb = b.norm();
  return na > 0 && nb > 0 ? std::acos(std::clamp(a.dot(b) / (na * nb), -1.0, 1.0)) : 0.0;
}

}  // namespace

std::vector<CreaseCorner> crease_corners(const SurfaceMesh& mesh, const Creases& creases, double spacing, double min_separation) {
  MESHFIT_ENSURE(spacing > 0 && min_separation >= 0, "crease_corners: spacing must be positive, min_separation non-negative");
  MESHFIT_ENSURE(creases.degree.size() == mesh.n_vertices(), "crease_corners: creases of another mesh");
  // The crease graph: per crease vertex, its crease neighbours and the edge lengths.
  const std::size_t nv = mesh.n_vertices();
  std::vector<std::vector<std::pair<std::int32_t, double>>> adjacent(nv);
  for (std::size_t e = 0; e < mesh.n_edges(); ++e) {
    if (!creases.is_crease[e]) continue;
    const Halfedge h = mesh.halfedge(Edge(e));
    const Vertex a = mesh.from_vertex(h), b = mesh.to_vertex(h);
    const double len = (mesh.position(a) - mesh.position(b)).norm();
    adjacent[a.index()].emplace_back(b.value(), len);
    adjacent[b.index()].emplace_back(a.value(), len);
  }

  // Crease lines: connected sets of crease edges; the short ones are left out.
  std::vector<std::int32_t> line(nv, -1);
  std::vector<double> line_length;
  for (std::size_t v = 0; v < nv; ++v) {
    if (adjacent[v].empty() || line[v] >= 0) continue;
    const auto id = static_cast<std::int32_t>(line_length.size());
    double total = 0;
    std::vector<std::int32_t> stack = {static_cast<std::int32_t>(v)};
    line[v] = id;
    while (!stack.empty()) {
      const std::int32_t u = stack.back();
      stack.pop_back();
      for (const auto& [w, len] : adjacent[static_cast<std::size_t>(u)]) {
        total += 0.5 * len;  // each edge is seen from both ends
        if (line[static_cast<std::size_t>(w)] < 0) {
          line[static_cast<std::size_t>(w)] = id;
          stack.push_back(w);
        }
      }
    }
    line_length.push_back(total);
  }
  auto kept_line = [&](std::size_t v) { return line[v] >= 0 && line_length[static_cast<std::size_t>(line[v])] >= 2 * min_separation; };

  std::vector<CreaseCorner> corners;
  std::vector<char> taken(mesh.n_faces(), 0);
  std::vector<double> dist(nv, std::numeric_limits<double>::infinity());
  using Entry = std::pair<double, std::int32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> near;  // Dijkstra queue
  auto add = [&](Vertex v) {
    // The untaken face with the largest angle at v.
    Face best;
    double best_angle = -1;
    mesh.for_each_outgoing(v, [&](Halfedge h) {
      const Face f = mesh.face(h);
      const double a = corner_angle(mesh, h);
      if (!taken[f.index()] && a > best_angle) {
        best_angle = a;
        best = f;
      }
    });
    const bool apart = std::none_of(corners.begin(), corners.end(), [&](const CreaseCorner& c) {
      return (mesh.position(c.vertex) - mesh.position(v)).squaredNorm() < min_separation * min_separation;
    });
    if (best.valid() && apart) {
      taken[best.index()] = 1;
      corners.push_back({v, best});
    }
    // Distances along the creases only fall: relax from v alone.
    dist[v.index()] = 0;
    near.push({0.0, v.value()});
    while (!near.empty()) {
      const auto [d, u] = near.top();
      near.pop();
      if (d > dist[static_cast<std::size_t>(u)]) continue;
      for (const auto& [w, len] : adjacent[static_cast<std::size_t>(u)])
        if (d + len < dist[static_cast<std::size_t>(w)]) {
          dist[static_cast<std::size_t>(w)] = d + len;
          near.push({d + len, w});
        }
    }
  };

  // 1. Where creases meet (most creases first), then where they end.
  std::vector<std::pair<std::int32_t, std::int32_t>> features;  // (-degree, vertex)
  for (std::size_t v = 0; v < nv; ++v)
    if (kept_line(v) && creases.degree[v] != 2) features.emplace_back(-creases.degree[v], static_cast<std::int32_t>(v));
  std::sort(features.begin(), features.end());
  for (const auto& [minus_degree, v] : features) add(Vertex(v));
  // 2. Farthest-point sampling along the creases: a lazy max-heap of (distance, vertex); distances
  // only fall, so an entry whose distance is still current is the farthest vertex.
  std::priority_queue<Entry> far;
  for (std::size_t v = 0; v < nv; ++v)
    if (kept_line(v) && creases.degree[v] == 2) far.push({dist[v], static_cast<std::int32_t>(v)});
  while (!far.empty()) {
    const auto [d, v] = far.top();
    far.pop();
    const double now = dist[static_cast<std::size_t>(v)];
    if (now != d) {
      if (now > spacing) far.push({now, v});
      continue;
    }
    if (d <= spacing) break;
    add(Vertex(v));
  }
  return corners;
}

}  // namespace meshfit

#include "meshfit/mesh/working_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>

namespace meshfit {
namespace {

//! One pass: splits the edges marked in `split` (per edge of `mesh`); appends the children's
//! origins (the parent's entry of `origin`) to `next_origin`.
SurfaceMesh split_marked(const SurfaceMesh& mesh, const std::vector<char>& split, const std::vector<Face>& origin,
                         std::vector<Face>& next_origin, std::size_t& n_split) {
  std::vector<Vec3> positions(mesh.positions().begin(), mesh.positions().end());
  std::vector<std::int32_t> midpoint(mesh.n_edges(), -1);
  for (std::size_t e = 0; e < mesh.n_edges(); ++e) {
    if (!split[e]) continue;
    const Halfedge h = mesh.halfedge(Edge(e));
    midpoint[e] = static_cast<std::int32_t>(positions.size());
    positions.push_back((mesh.position(mesh.from_vertex(h)) + mesh.position(mesh.to_vertex(h))) / 2.0);
    ++n_split;
  }
  std::vector<std::array<std::int32_t, 3>> triangles;
  triangles.reserve(mesh.n_faces() + 3 * (positions.size() - mesh.n_vertices()));
  next_origin.clear();
  next_origin.reserve(triangles.capacity());
  const auto distance = [&](std::int32_t a, std::int32_t b) {
    return (positions[static_cast<std::size_t>(a)] - positions[static_cast<std::size_t>(b)]).squaredNorm();
  };
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
    const auto& t = mesh.triangles()[f];
    std::array<std::int32_t, 3> m{};  // m[i] on the edge t[i] -> t[i + 1]
    int n = 0;
    for (int i = 0; i < 3; ++i) {
      m[static_cast<std::size_t>(i)] = midpoint[mesh.edge(mesh.halfedge(Face(f), i)).index()];
      n += m[static_cast<std::size_t>(i)] >= 0;
    }
    const std::size_t before = triangles.size();
    if (n == 0) {
      triangles.push_back(t);
    } else if (n == 3) {
      triangles.push_back({t[0], m[0], m[2]});
      triangles.push_back({m[0], t[1], m[1]});
      triangles.push_back({m[2], m[1], t[2]});
      triangles.push_back({m[0], m[1], m[2]});
    } else if (n == 1) {
      std::size_t i = 0;
      while (m[i] < 0) ++i;
      const std::int32_t a = t[i], b = t[(i + 1) % 3], c = t[(i + 2) % 3];
      triangles.push_back({a, m[i], c});
      triangles.push_back({m[i], b, c});
    } else {
      // The unsplit edge is t[i] -> t[i + 1]; the corner between the two split edges is cut off.
      std::size_t i = 0;
      while (m[i] >= 0) ++i;
      const std::int32_t a = t[i], b = t[(i + 1) % 3], c = t[(i + 2) % 3];
      const std::int32_t mbc = m[(i + 1) % 3], mca = m[(i + 2) % 3];
      triangles.push_back({mbc, c, mca});
      // The quad a, b, mbc, mca: cut along its shorter diagonal.
      if (distance(a, mbc) <= distance(b, mca)) {
        triangles.push_back({a, b, mbc});
        triangles.push_back({a, mbc, mca});
      } else {
        triangles.push_back({a, b, mca});
        triangles.push_back({b, mbc, mca});
      }
    }
    next_origin.insert(next_origin.end(), triangles.size() - before, origin[f]);
  }
  return SurfaceMesh::from_triangles(std::move(positions), std::move(triangles));
}

}  // namespace

EdgeSplitResult split_long_edges(const SurfaceMesh& mesh, double max_length, std::size_t max_faces) {
  EdgeSplitResult r;
  r.face_origin.resize(mesh.n_faces());
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) r.face_origin[f] = Face(f);
  const double limit = max_length * max_length;
  std::vector<char> split;
  std::vector<Face> next_origin;
  // The input is only copied when an edge is split.
  const SurfaceMesh* current = &mesh;
  while (max_length > 0 && std::isfinite(max_length)) {
    const SurfaceMesh& m = *current;
    split.assign(m.n_edges(), 0);
    std::size_t new_faces = 0;
    for (std::size_t e = 0; e < m.n_edges(); ++e) {
      const Halfedge h = m.halfedge(Edge(e));
      if ((m.position(m.from_vertex(h)) - m.position(m.to_vertex(h))).squaredNorm() <= limit) continue;
      split[e] = 1;
      new_faces += m.is_boundary(h) ? 1 : 2;  // each face beside a split edge gains one triangle
    }
    if (new_faces == 0) break;
    if (m.n_faces() + new_faces > max_faces) {
      r.stopped_at_max_faces = true;
      break;
    }
    SurfaceMesh next = split_marked(m, split, r.face_origin, next_origin, r.split_edges);
    r.mesh = std::move(next);
    current = &r.mesh;
    r.face_origin.swap(next_origin);
    ++r.passes;
  }
  if (current == &mesh) r.mesh = mesh;
  return r;
}

WorkingMesh make_working_mesh(std::shared_ptr<const SurfaceMesh> input, double tile_radius, double edge_fraction, double max_growth,
                              std::size_t min_budget) {
  WorkingMesh w;
  const double max_length = tile_radius * edge_fraction;
  const auto budget = static_cast<std::size_t>(std::max(max_growth * static_cast<double>(input->n_faces()), static_cast<double>(min_budget)));
  bool any_long = false;
  if (max_length > 0 && std::isfinite(max_length))
    for (std::size_t e = 0; e < input->n_edges() && !any_long; ++e) {
      const Halfedge h = input->halfedge(Edge(e));
      any_long = (input->position(input->from_vertex(h)) - input->position(input->to_vertex(h))).norm() > max_length;
    }
  if (any_long) {
    EdgeSplitResult r = split_long_edges(*input, max_length, budget);
    w.stopped_at_max_faces = r.stopped_at_max_faces;
    if (r.split_edges > 0) {
      w.mesh = std::make_shared<const SurfaceMesh>(std::move(r.mesh));
      w.face_origin = std::move(r.face_origin);
      w.split_edges = r.split_edges;
      return w;
    }
  }
  w.mesh = std::move(input);
  return w;
}

}  // namespace meshfit

#include "meshfit/mesh/surface_mesh.h"

#include <algorithm>
#include <string>

#include "meshfit/core/error.h"
#include "meshfit/mesh/detail/connectivity.h"
#include "meshfit/mesh/polygon_soup.h"

namespace meshfit {

namespace {

std::string vertex_text(std::int32_t v) { return "vertex " + std::to_string(v); }

}  // namespace

namespace detail {

SurfaceMesh assemble_surface_mesh(std::vector<Vec3> positions, std::vector<std::array<std::int32_t, 3>> triangles,
                                  std::vector<std::int32_t> opposite, std::vector<std::int32_t> vertex_halfedge) {
  SurfaceMesh m;
  m.positions_ = std::move(positions);
  m.triangles_ = std::move(triangles);
  m.opposite_ = std::move(opposite);
  m.vertex_halfedge_ = std::move(vertex_halfedge);
  // Edges, numbered by their smaller halfedge.
  const std::size_t nh = m.opposite_.size();
  m.halfedge_edge_.resize(nh);
  m.edge_halfedge_.clear();
  m.edge_halfedge_.reserve(nh / 2 + 16);
  for (std::size_t hs = 0; hs < nh; ++hs) {
    const auto o = m.opposite_[hs];
    if (o < 0 || static_cast<std::int32_t>(hs) < o) {
      const auto e = static_cast<std::int32_t>(m.edge_halfedge_.size());
      m.edge_halfedge_.push_back(static_cast<std::int32_t>(hs));
      m.halfedge_edge_[hs] = e;
      if (o >= 0) m.halfedge_edge_[static_cast<std::size_t>(o)] = e;
    }
  }
  return m;
}

}  // namespace detail

SurfaceMesh SurfaceMesh::from_triangles(std::vector<Vec3> positions, std::vector<std::array<std::int32_t, 3>> triangles) {
  const auto nv = static_cast<std::int64_t>(positions.size());
  for (std::size_t f = 0; f < triangles.size(); ++f)
    for (int i = 0; i < 3; ++i) {
      const auto v = triangles[f][i];
      if (v < 0 || v >= nv)
        throw TopologyError("triangle " + std::to_string(f) + " names vertex " + std::to_string(v) + " of " +
                            std::to_string(nv));
      if (triangles[f][i] == triangles[f][(i + 1) % 3])
        throw TopologyError("triangle " + std::to_string(f) + " repeats " + vertex_text(v));
    }

  // Opposites: the unique halfedge b->a for every a->b. The first halfedge (ascending) that
  // shares its edge with another one in the same direction is reported.
  detail::EdgeMatch match = detail::match_edges(positions.size(), triangles);
  std::int32_t first = -1, second = -1;
  auto same_direction = [&](std::int32_t h, std::int32_t g) {
    return detail::tail_vertex(triangles, h) == detail::tail_vertex(triangles, g);
  };
  auto candidate = [&](std::int32_t h, std::int32_t g) {
    if (first < 0 || h < first) first = h, second = g;
  };
  for (std::size_t hs = 0; match.same_direction > 0 && hs < match.partner.size(); ++hs) {
    const auto h = static_cast<std::int32_t>(hs), g = match.partner[hs];
    if (g >= 0 && same_direction(h, g)) {
      candidate(h, g);
      break;
    }
  }
  for (const auto& edge : match.crowded)
    for (const auto h : edge) {
      const auto g = std::find_if(edge.begin(), edge.end(), [&](std::int32_t k) { return k != h && same_direction(h, k); });
      if (g != edge.end()) {
        candidate(h, *g);
        break;
      }
    }
  if (first >= 0)
    throw TopologyError("edge " + vertex_text(detail::tail_vertex(triangles, first)) + " - " +
                        vertex_text(detail::head_vertex(triangles, first)) + " is used twice in the same direction (triangles " +
                        std::to_string(first / 3) + " and " + std::to_string(second / 3) + ")");

  // Vertex halfedges, with the check that the faces around each vertex are one fan.
  const std::vector<detail::VertexStart> starts = detail::vertex_starts(positions.size(), triangles, match.partner);
  const std::vector<std::int32_t> bad = detail::bad_vertices(starts, match.partner);
  if (!bad.empty()) {
    const std::int32_t v = bad.front();
    if (starts[static_cast<std::size_t>(v)].degree == 0) throw TopologyError(vertex_text(v) + " is used by no triangle");
    throw TopologyError(vertex_text(v) + " is non-manifold: its triangles form several fans");
  }
  std::vector<std::int32_t> vertex_halfedge(starts.size());
  for (std::size_t v = 0; v < starts.size(); ++v) vertex_halfedge[v] = starts[v].start;
  return detail::assemble_surface_mesh(std::move(positions), std::move(triangles), std::move(match.partner),
                                       std::move(vertex_halfedge));
}

std::size_t SurfaceMesh::valence(Vertex v) const {
  std::size_t n = 0;
  for_each_outgoing(v, [&](Halfedge) { ++n; });
  return n;
}

Vec3 SurfaceMesh::centroid(Face f) const {
  const auto& t = triangles_[f.index()];
  return (positions_[static_cast<std::size_t>(t[0])] + positions_[static_cast<std::size_t>(t[1])] +
          positions_[static_cast<std::size_t>(t[2])]) /
         3.0;
}

Vec3 SurfaceMesh::face_normal(Face f) const {
  const auto& t = triangles_[f.index()];
  const Vec3& a = positions_[static_cast<std::size_t>(t[0])];
  const Vec3 n = (positions_[static_cast<std::size_t>(t[1])] - a).cross(positions_[static_cast<std::size_t>(t[2])] - a);
  const double len = n.norm();
  return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

SurfaceMesh::Box SurfaceMesh::bounding_box() const {
  Box box;
  if (positions_.empty()) return box;
  box.lo = box.hi = positions_.front();
  for (const Vec3& p : positions_) {
    box.lo = box.lo.cwiseMin(p);
    box.hi = box.hi.cwiseMax(p);
  }
  return box;
}

double SurfaceMesh::face_area(Face f) const {
  const auto& t = triangles_[f.index()];
  const Vec3& a = positions_[static_cast<std::size_t>(t[0])];
  return 0.5 * (positions_[static_cast<std::size_t>(t[1])] - a).cross(positions_[static_cast<std::size_t>(t[2])] - a).norm();
}

PolygonSoup to_soup(const SurfaceMesh& mesh, std::string source) {
  PolygonSoup soup;
  soup.source = std::move(source);
  soup.format = MeshFormat::generated;
  soup.positions.assign(mesh.positions().begin(), mesh.positions().end());
  soup.face_indices.reserve(3 * mesh.n_faces());
  soup.face_offsets.reserve(mesh.n_faces() + 1);
  soup.face_lines.reserve(mesh.n_faces());
  for (const auto& t : mesh.triangles()) {
    const std::int64_t idx[3] = {t[0], t[1], t[2]};
    soup.add_face(idx);
  }
  return soup;
}

}  // namespace meshfit

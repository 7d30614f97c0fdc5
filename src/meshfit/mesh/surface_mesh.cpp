#include "meshfit/mesh/surface_mesh.h"

#include <string>

#include "meshfit/core/error.h"
#include "meshfit/mesh/detail/connectivity.h"
#include "meshfit/mesh/polygon_soup.h"

namespace meshfit {

namespace detail {

OutgoingHalfedges outgoing_halfedges(std::size_t n_vertices, std::span<const std::array<std::int32_t, 3>> triangles) {
  OutgoingHalfedges out;
  out.offsets.assign(n_vertices + 1, 0);
  for (const auto& t : triangles)
    for (int i = 0; i < 3; ++i) ++out.offsets[static_cast<std::size_t>(t[i]) + 1];
  for (std::size_t v = 0; v < n_vertices; ++v) out.offsets[v + 1] += out.offsets[v];
  out.halfedges.resize(3 * triangles.size());
  std::vector<std::int32_t> fill(out.offsets.begin(), out.offsets.end() - 1);
  for (std::size_t f = 0; f < triangles.size(); ++f)
    for (int i = 0; i < 3; ++i)
      out.halfedges[static_cast<std::size_t>(fill[static_cast<std::size_t>(triangles[f][i])]++)] =
          static_cast<std::int32_t>(3 * f + static_cast<std::size_t>(i));
  return out;
}

}  // namespace detail

namespace {

std::int32_t tri_vertex(std::span<const std::array<std::int32_t, 3>> t, std::int32_t h) {
  return t[static_cast<std::size_t>(h / 3)][static_cast<std::size_t>(h % 3)];
}
std::int32_t tri_next(std::int32_t h) { return h % 3 == 2 ? h - 2 : h + 1; }
std::int32_t tri_prev(std::int32_t h) { return h % 3 == 0 ? h + 2 : h - 1; }

std::string vertex_text(std::int32_t v) { return "vertex " + std::to_string(v); }

}  // namespace

SurfaceMesh SurfaceMesh::from_triangles(std::vector<Vec3> positions, std::vector<std::array<std::int32_t, 3>> triangles) {
  SurfaceMesh m;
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
  m.positions_ = std::move(positions);
  m.triangles_ = std::move(triangles);
  const auto& t = m.triangles_;
  const std::size_t nh = 3 * t.size();
  const auto out = detail::outgoing_halfedges(m.positions_.size(), t);

  // Opposites: the unique halfedge b->a for every a->b.
  m.opposite_.assign(nh, -1);
  for (std::size_t hs = 0; hs < nh; ++hs) {
    const auto h = static_cast<std::int32_t>(hs);
    const auto a = tri_vertex(t, h);
    const auto b = tri_vertex(t, tri_next(h));
    for (auto k = out.offsets[static_cast<std::size_t>(a)]; k < out.offsets[static_cast<std::size_t>(a) + 1]; ++k) {
      const auto g = out.halfedges[static_cast<std::size_t>(k)];
      if (g != h && tri_vertex(t, tri_next(g)) == b)
        throw TopologyError("edge " + vertex_text(a) + " - " + vertex_text(b) + " is used twice in the same direction (triangles " +
                            std::to_string(h / 3) + " and " + std::to_string(g / 3) + ")");
    }
    for (auto k = out.offsets[static_cast<std::size_t>(b)]; k < out.offsets[static_cast<std::size_t>(b) + 1]; ++k) {
      const auto g = out.halfedges[static_cast<std::size_t>(k)];
      if (tri_vertex(t, tri_next(g)) == a) {
        m.opposite_[hs] = g;
        break;
      }
    }
  }

  // Edges.
  m.halfedge_edge_.assign(nh, -1);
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

  // Vertex halfedges, with the check that the faces around each vertex are one fan.
  m.vertex_halfedge_.assign(m.positions_.size(), -1);
  for (std::size_t v = 0; v < m.positions_.size(); ++v) {
    const auto begin = out.offsets[v], end = out.offsets[v + 1];
    if (begin == end) throw TopologyError(vertex_text(static_cast<std::int32_t>(v)) + " is used by no triangle");
    std::int32_t start = out.halfedges[static_cast<std::size_t>(begin)];
    int n_boundary = 0;
    for (auto k = begin; k < end; ++k) {
      const auto h = out.halfedges[static_cast<std::size_t>(k)];
      if (m.opposite_[static_cast<std::size_t>(h)] < 0) {
        start = h;
        ++n_boundary;
      }
    }
    m.vertex_halfedge_[v] = start;
    std::int32_t count = 0;
    std::int32_t h = start;
    do {
      ++count;
      h = m.opposite_[static_cast<std::size_t>(tri_prev(h))];
    } while (h >= 0 && h != start && count <= end - begin);
    if (n_boundary > 1 || count != end - begin)
      throw TopologyError(vertex_text(static_cast<std::int32_t>(v)) + " is non-manifold: its triangles form several fans");
  }
  return m;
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

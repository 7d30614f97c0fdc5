#include "meshfit/mesh/refine.h"

#include <array>
#include <string>

#include "meshfit/core/error.h"

namespace meshfit {

RefineResult refine_faces(const SurfaceMesh& mesh, std::span<const char> marked_faces) {
  const std::size_t nf = mesh.n_faces();
  if (marked_faces.size() != nf)
    throw InvalidInputError("refine_faces: " + std::to_string(marked_faces.size()) + " marks for a mesh with " + std::to_string(nf) +
                            " faces");

  // Split edges: every edge of a marked face, then (red closure) every edge of a face with two
  // split edges, until no face has exactly two.
  std::vector<std::uint8_t> split(mesh.n_edges(), 0), red(nf, 0);
  std::vector<std::int32_t> work;
  auto make_red = [&](std::size_t f) {
    red[f] = 1;
    for (int i = 0; i < 3; ++i) {
      const Halfedge h = mesh.halfedge(Face(f), i);
      const std::size_t e = mesh.edge(h).index();
      if (split[e]) continue;
      split[e] = 1;
      const Halfedge o = mesh.opposite(h);
      if (o.valid()) work.push_back(mesh.face(o).value());
    }
  };
  for (std::size_t f = 0; f < nf; ++f)
    if (marked_faces[f]) make_red(f);
  while (!work.empty()) {
    const auto f = static_cast<std::size_t>(work.back());
    work.pop_back();
    if (red[f]) continue;
    int n_split = 0;
    for (int i = 0; i < 3; ++i) n_split += split[mesh.edge(mesh.halfedge(Face(f), i)).index()];
    if (n_split >= 2) make_red(f);
  }

  // One new vertex per split edge, in edge order.
  std::vector<Vec3> positions(mesh.positions().begin(), mesh.positions().end());
  std::vector<std::int32_t> midpoint(mesh.n_edges(), -1);
  RefineResult r;
  for (std::size_t e = 0; e < mesh.n_edges(); ++e) {
    if (!split[e]) continue;
    const Halfedge h = mesh.halfedge(Edge(e));
    const Vec3& a = mesh.position(mesh.from_vertex(h));
    const Vec3& b = mesh.position(mesh.to_vertex(h));
    midpoint[e] = static_cast<std::int32_t>(positions.size());
    positions.push_back((a + b) / 2.0);
    ++r.split_edges;
  }

  // Faces: red 1-to-4, green 1-to-2, the rest as they are; children keep the parent's orientation.
  std::vector<std::array<std::int32_t, 3>> triangles;
  triangles.reserve(nf + 3 * r.split_edges);
  r.face_origin.reserve(nf + 3 * r.split_edges);
  for (std::size_t f = 0; f < nf; ++f) {
    const auto& t = mesh.triangles()[f];
    std::array<std::int32_t, 3> m{};
    int n_split = 0, split_at = -1;
    for (int i = 0; i < 3; ++i) {
      m[static_cast<std::size_t>(i)] = midpoint[mesh.edge(mesh.halfedge(Face(f), i)).index()];  // on edge t[i] -> t[i+1]
      if (m[static_cast<std::size_t>(i)] >= 0) {
        ++n_split;
        split_at = i;
      }
    }
    const std::size_t before = triangles.size();
    if (n_split == 3) {
      triangles.push_back({t[0], m[0], m[2]});
      triangles.push_back({m[0], t[1], m[1]});
      triangles.push_back({m[2], m[1], t[2]});
      triangles.push_back({m[0], m[1], m[2]});
      ++r.red_faces;
    } else if (n_split == 1) {
      const auto i = static_cast<std::size_t>(split_at);
      const std::int32_t a = t[i], b = t[(i + 1) % 3], c = t[(i + 2) % 3];
      triangles.push_back({a, m[i], c});
      triangles.push_back({m[i], b, c});
      ++r.green_faces;
    } else {
      if (n_split != 0) throw InternalError("refine_faces: face " + std::to_string(f) + " has 2 split edges after closure");
      triangles.push_back(t);
    }
    r.face_origin.insert(r.face_origin.end(), triangles.size() - before, Face(f));
  }
  r.mesh = SurfaceMesh::from_triangles(std::move(positions), std::move(triangles));
  return r;
}

std::vector<char> mark_faces_near(const SurfaceMesh& mesh, std::span<const Face> faces, std::span<const Vertex> vertices, int rings) {
  std::vector<char> marked(mesh.n_faces(), 0);
  std::vector<char> seen_vertex(mesh.n_vertices(), 0);
  std::vector<std::int32_t> front;
  auto mark = [&](Face f) {
    if (!f.valid() || f.index() >= mesh.n_faces() || marked[f.index()]) return;
    marked[f.index()] = 1;
    front.push_back(f.value());
  };
  auto mark_around = [&](Vertex v) {
    if (!v.valid() || v.index() >= mesh.n_vertices() || seen_vertex[v.index()]) return;
    seen_vertex[v.index()] = 1;
    mesh.for_each_outgoing(v, [&](Halfedge h) { mark(mesh.face(h)); });
  };
  for (Face f : faces) mark(f);
  for (Vertex v : vertices) mark_around(v);
  for (int ring = 0; ring < rings; ++ring) {
    std::vector<std::int32_t> current;
    current.swap(front);
    for (const std::int32_t f : current)
      for (const Vertex v : mesh.vertices(Face(f))) mark_around(v);
  }
  return marked;
}

}  // namespace meshfit

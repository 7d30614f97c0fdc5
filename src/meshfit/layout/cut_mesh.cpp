#include "meshfit/layout/cut_mesh.h"

#include <algorithm>
#include <string>
#include <unordered_map>

#include "meshfit/core/error.h"
#include "meshfit/mesh/triangulate_polygon.h"

namespace meshfit {
namespace {

using Tri = std::array<std::int32_t, 3>;


// Is the segment between a and b part of an edge of the mesh (so it needs no cut)?
bool along_edge(const SurfaceMesh& mesh, const SurfacePoint& a, const SurfacePoint& b) {
  auto on = [&](const SurfacePoint& v, const SurfacePoint& e) {  // vertex v is an end of e's edge
    return v.vertex == mesh.from_vertex(e.halfedge) || v.vertex == mesh.to_vertex(e.halfedge);
  };
  if (a.is_vertex() && b.is_vertex()) return true;  // two vertices sharing a face share an edge
  if (!a.is_vertex() && !b.is_vertex()) return mesh.edge(a.halfedge) == mesh.edge(b.halfedge);
  return a.is_vertex() ? on(a, b) : on(b, a);
}

}  // namespace

SurfacePoint snap_point(const SurfaceMesh& mesh, const SurfacePoint& p, double snap_fraction) {
  if (p.is_vertex()) return p;
  if (p.t <= snap_fraction) return SurfacePoint::at_vertex(mesh.from_vertex(p.halfedge));
  if (p.t >= 1 - snap_fraction) return SurfacePoint::at_vertex(mesh.to_vertex(p.halfedge));
  return canonical_point(mesh, p);
}

std::vector<SurfacePoint> snap_path(const SurfaceMesh& mesh, const std::vector<SurfacePoint>& path, double snap_fraction) {
  std::vector<SurfacePoint> out;
  out.reserve(path.size());
  for (const SurfacePoint& raw : path) {
    const SurfacePoint p = snap_point(mesh, raw, snap_fraction);
    if (out.empty() || !same_point(mesh, out.back(), p)) out.push_back(p);
  }
  return out;
}

CutResult cut_mesh(const SurfaceMesh& mesh, std::span<const std::vector<SurfacePoint>> curves, const CutOptions& options) {
  CutResult result;
  std::vector<Vec3> positions(mesh.positions().begin(), mesh.positions().end());

  // 1. Canonical, snapped points; one new vertex per distinct edge point.
  std::vector<std::vector<SurfacePoint>> clean(curves.size());
  std::unordered_map<std::int32_t, std::vector<std::pair<double, std::int32_t>>> edge_points;  // edge -> (t, vertex)
  auto vertex_of = [&](const SurfacePoint& p) -> std::int32_t {
    if (p.is_vertex()) return p.vertex.value();
    auto& list = edge_points[mesh.edge(p.halfedge).value()];
    for (const auto& [t, v] : list)
      if (t == p.t) return v;
    const auto v = static_cast<std::int32_t>(positions.size());
    positions.push_back(p.position(mesh));
    list.emplace_back(p.t, v);
    return v;
  };
  result.curves.resize(curves.size());
  for (std::size_t c = 0; c < curves.size(); ++c) {
    clean[c] = snap_path(mesh, curves[c], options.snap_fraction);
    for (const SurfacePoint& p : clean[c]) result.curves[c].push_back(Vertex(vertex_of(p)));
  }

  // 2. Chords: curve segments that run through the inside of a face.
  std::unordered_map<std::int32_t, std::vector<std::pair<std::int32_t, std::int32_t>>> chords;  // face -> (vertex, vertex)
  std::vector<Face> fa, fb;
  for (std::size_t c = 0; c < clean.size(); ++c) {
    for (std::size_t i = 0; i + 1 < clean[c].size(); ++i) {
      const SurfacePoint& a = clean[c][i];
      const SurfacePoint& b = clean[c][i + 1];
      faces_containing(mesh, a, fa);
      faces_containing(mesh, b, fb);
      Face common;
      for (Face f : fa)
        if (std::find(fb.begin(), fb.end(), f) != fb.end()) common = f;
      if (!common.valid())
        throw InvalidInputError("cut: points " + std::to_string(i) + " and " + std::to_string(i + 1) + " of curve " +
                                std::to_string(c) + " share no face");
      if (along_edge(mesh, a, b)) continue;
      chords[common.value()].emplace_back(result.curves[c][i].value(), result.curves[c][i + 1].value());
    }
  }

  // 3. Faces: untouched ones are copied; the others become a polygon (corners plus edge points),
  //    split along their chords and triangulated.
  std::vector<Tri> tris;
  tris.reserve(mesh.n_faces() + 4 * edge_points.size());
  result.face_origin.reserve(tris.capacity());
  std::vector<std::int64_t> polygon;
  std::vector<std::vector<std::int64_t>> pieces;
  std::vector<Tri> piece_tris;
  for (std::size_t fs = 0; fs < mesh.n_faces(); ++fs) {
    const Face f(fs);
    polygon.clear();
    for (int i = 0; i < 3; ++i) {
      const Halfedge h = mesh.halfedge(f, i);
      polygon.push_back(mesh.from_vertex(h).value());
      auto it = edge_points.find(mesh.edge(h).value());
      if (it == edge_points.end()) continue;
      auto pts = it->second;
      const bool forward = mesh.halfedge(mesh.edge(h)) == h;
      std::sort(pts.begin(), pts.end(), [&](const auto& x, const auto& y) { return forward ? x.first < y.first : x.first > y.first; });
      for (const auto& pt : pts) polygon.push_back(pt.second);
    }
    auto chord_it = chords.find(f.value());
    if (polygon.size() == 3 && chord_it == chords.end()) {
      tris.push_back(mesh.triangles()[fs]);
      result.face_origin.push_back(f);
      continue;
    }
    pieces.assign(1, polygon);
    if (chord_it != chords.end()) {
      for (const auto& [a, b] : chord_it->second) {
        bool split = false;
        for (std::size_t k = 0; k < pieces.size() && !split; ++k) {
          auto& piece = pieces[k];
          const auto ia = std::find(piece.begin(), piece.end(), a), ib = std::find(piece.begin(), piece.end(), b);
          if (ia == piece.end() || ib == piece.end()) continue;
          auto i = static_cast<std::size_t>(ia - piece.begin()), j = static_cast<std::size_t>(ib - piece.begin());
          if (i > j) std::swap(i, j);
          if (j - i == 1 || (i == 0 && j == piece.size() - 1)) {
            split = true;  // already a side of the piece
            break;
          }
          std::vector<std::int64_t> first(piece.begin() + static_cast<std::ptrdiff_t>(i), piece.begin() + static_cast<std::ptrdiff_t>(j) + 1);
          std::vector<std::int64_t> second(piece.begin() + static_cast<std::ptrdiff_t>(j), piece.end());
          second.insert(second.end(), piece.begin(), piece.begin() + static_cast<std::ptrdiff_t>(i) + 1);
          piece = std::move(first);
          pieces.push_back(std::move(second));
          split = true;
        }
        if (!split) throw InvalidInputError("cut: curves cross inside face " + std::to_string(fs));
      }
    }
    for (const auto& piece : pieces) {
      piece_tris.clear();
      triangulate_polygon(positions, piece, piece_tris);
      for (const Tri& t : piece_tris) {
        tris.push_back(t);
        result.face_origin.push_back(f);
      }
    }
  }
  result.mesh = SurfaceMesh::from_triangles(std::move(positions), std::move(tris));
  return result;
}

}  // namespace meshfit

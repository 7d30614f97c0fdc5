#include "meshfit/layout/rough_layout.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "meshfit/core/error.h"
#include "meshfit/mesh/shortest_path.h"
#include "meshfit/mesh/topology.h"
#include "meshfit/segmentation/plane_walk.h"

namespace meshfit {
namespace {

using TilePair = std::pair<int, int>;  // smaller tile id first

std::string at(const SurfaceMesh& m, Vertex v) {
  const Vec3& p = m.position(v);
  return "vertex " + std::to_string(v.value()) + " at (" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " +
         std::to_string(p.z()) + ")";
}

// The shared boundary of two adjacent tiles: a chain of edges with tile `a` on the left.
struct Chain {
  int a = -1, b = -1;
  std::vector<Vertex> vertices;
  std::vector<Halfedge> halfedges;  // halfedges[i] runs vertices[i] -> vertices[i+1], its face in tile a
  CurveId curve;
};

// Where segments of curves lie inside faces, to tell whether a new path touches or crosses them.
class Occupancy {
 public:
  explicit Occupancy(const SurfaceMesh& m) : m_(m), face_segments_(m.n_faces()), vertex_curves_(m.n_vertices()) {}

  void add(CurveId k, const std::vector<SurfacePoint>& path) { visit(k, path, true); }
  void remove(CurveId k, const std::vector<SurfacePoint>& path) { visit(k, path, false); }

  // Whether `path` (for curve k, ends at corners) touches or crosses any other curve.
  bool conflicts(CurveId k, const std::vector<SurfacePoint>& path) const {
    const Vertex a = path.front().vertex, b = path.back().vertex;
    for (std::size_t i = 1; i + 1 < path.size(); ++i)
      if (path[i].is_vertex())
        for (CurveId other : vertex_curves_[path[i].vertex.index()])
          if (other != k) return true;
    std::vector<Face> faces;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      segment_faces(path[i], path[i + 1], faces);
      for (Face f : faces) {
        const double p = param(f, path[i]), q = param(f, path[i + 1]);
        for (const Segment& s : face_segments_[f.index()]) {
          if (s.curve == k) continue;
          // Touching at a shared end corner is allowed; anywhere else it is not.
          auto shared_corner = [&](double x, const SurfacePoint& pt) {
            return pt.is_vertex() && (pt.vertex == a || pt.vertex == b) && x == std::floor(x);
          };
          const bool touch_p = (p == s.p || p == s.q) && !shared_corner(p, path[i]);
          const bool touch_q = (q == s.p || q == s.q) && !shared_corner(q, path[i + 1]);
          if (touch_p || touch_q || interleaved(p, q, s.p, s.q)) return true;
        }
      }
    }
    return false;
  }

 private:
  struct Segment {
    CurveId curve;
    double p, q;  // positions on the face's perimeter: vertex i at i, a point on edge i at i + t
  };

  static bool strictly_between(double x, double lo, double hi) { return x > lo && x < hi; }
  static bool interleaved(double p, double q, double r, double s) {
    const double lo = std::min(p, q), hi = std::max(p, q);
    const bool r_in = strictly_between(r, lo, hi), s_in = strictly_between(s, lo, hi);
    const bool r_out = r < lo || r > hi, s_out = s < lo || s > hi;
    return (r_in && s_out) || (s_in && r_out);
  }

  double param(Face f, const SurfacePoint& pt) const {
    for (int i = 0; i < 3; ++i) {
      const Halfedge h = m_.halfedge(f, i);
      if (pt.is_vertex()) {
        if (m_.from_vertex(h) == pt.vertex) return i;
      } else if (m_.edge(h) == m_.edge(pt.halfedge)) {
        return i + (h == pt.halfedge ? pt.t : 1 - pt.t);
      }
    }
    return -1;  // not on this face (never for the faces segment_faces returns)
  }

  // Faces in which the segment between two consecutive path points lies (two along an interior edge).
  void segment_faces(const SurfacePoint& x, const SurfacePoint& y, std::vector<Face>& out) const {
    out.clear();
    auto faces_of = [&](const SurfacePoint& p, std::vector<Face>& fs) {
      fs.clear();
      if (p.is_vertex()) {
        m_.for_each_outgoing(p.vertex, [&](Halfedge h) { fs.push_back(m_.face(h)); });
      } else {
        fs.push_back(m_.face(p.halfedge));
        if (!m_.is_boundary(p.halfedge)) fs.push_back(m_.face(m_.opposite(p.halfedge)));
      }
    };
    std::vector<Face> fx, fy;
    faces_of(x, fx);
    faces_of(y, fy);
    for (Face f : fx)
      if (std::find(fy.begin(), fy.end(), f) != fy.end()) out.push_back(f);
  }

  void visit(CurveId k, const std::vector<SurfacePoint>& path, bool add) {
    for (const SurfacePoint& pt : path)
      if (pt.is_vertex()) {
        auto& list = vertex_curves_[pt.vertex.index()];
        if (add) list.push_back(k);
        else list.erase(std::remove(list.begin(), list.end(), k), list.end());
      }
    std::vector<Face> faces;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      segment_faces(path[i], path[i + 1], faces);
      for (Face f : faces) {
        auto& list = face_segments_[f.index()];
        if (add) list.push_back({k, param(f, path[i]), param(f, path[i + 1])});
        else list.erase(std::remove_if(list.begin(), list.end(), [&](const Segment& s) { return s.curve == k; }), list.end());
      }
    }
  }

  const SurfaceMesh& m_;
  std::vector<std::vector<Segment>> face_segments_;
  std::vector<std::vector<CurveId>> vertex_curves_;
};

class Builder {
 public:
  Builder(std::shared_ptr<const SurfaceMesh> mesh, const TilePartition& tiles, const RoughLayoutOptions& options)
      : mesh_ptr_(std::move(mesh)), m_(*mesh_ptr_), tiles_(tiles), options_(options) {}

  RoughLayout run() {
    RoughLayout r{PatchLayout(mesh_ptr_), {}, {}};
    tile_.resize(m_.n_faces());
    for (std::size_t f = 0; f < m_.n_faces(); ++f) tile_[f] = tiles_.tile_of_face[f].value();
    collect_chains();
    place_corners(r);
    route_curves(r);
    make_patches(r);
    r.layout.update_wings();
    if (options_.smooth) smooth_curves(r);
    r.report.curves = r.layout.n_alive_curves();
    return r;
  }

 private:
  // Distinct tiles around v, counter-clockwise (a tile whose fan is split appears once per fan).
  std::vector<int> tiles_around(Vertex v) const {
    std::vector<int> seq;
    m_.for_each_outgoing(v, [&](Halfedge h) {
      const int t = tile_[m_.face(h).index()];
      if (seq.empty() || seq.back() != t) seq.push_back(t);
    });
    if (seq.size() > 1 && !m_.is_boundary(v) && seq.front() == seq.back()) seq.pop_back();
    return seq;
  }

  void collect_chains() {
    for (std::size_t e = 0; e < m_.n_edges(); ++e) {
      const Halfedge h = m_.halfedge(Edge(e));
      if (m_.is_boundary(h)) continue;
      const int t1 = tile_[m_.face(h).index()], t2 = tile_[m_.face(m_.opposite(h)).index()];
      if (t1 == t2) continue;
      Chain& c = chains_[{std::min(t1, t2), std::max(t1, t2)}];
      c.a = std::min(t1, t2);
      c.b = std::max(t1, t2);
      c.halfedges.push_back(t1 == c.a ? h : m_.opposite(h));
    }
    for (auto& [pair, c] : chains_) {
      // Order the halfedges head to tail; the start is the only tail that is no halfedge's head.
      std::map<std::int32_t, Halfedge> by_from;
      std::map<std::int32_t, int> heads;
      for (Halfedge h : c.halfedges) {
        by_from[m_.from_vertex(h).value()] = h;
        ++heads[m_.to_vertex(h).value()];
      }
      Halfedge start;
      for (const auto& [v, h] : by_from)
        if (!heads.count(v)) start = h;
      if (!start.valid() || by_from.size() != c.halfedges.size())
        throw TopologyError("rough layout: the boundary between tiles " + std::to_string(c.a) + " and " + std::to_string(c.b) +
                            " is not a single open chain (run validate_tiles)");
      std::vector<Halfedge> ordered;
      for (Halfedge h = start;;) {
        ordered.push_back(h);
        auto it = by_from.find(m_.to_vertex(h).value());
        if (it == by_from.end()) break;
        h = it->second;
        if (ordered.size() > c.halfedges.size()) break;
      }
      if (ordered.size() != c.halfedges.size())
        throw TopologyError("rough layout: the boundary between tiles " + std::to_string(c.a) + " and " + std::to_string(c.b) +
                            " has branches (run validate_tiles)");
      c.halfedges = std::move(ordered);
      c.vertices.push_back(m_.from_vertex(c.halfedges.front()));
      for (Halfedge h : c.halfedges) c.vertices.push_back(m_.to_vertex(h));
    }
  }

  void place_corners(RoughLayout& r) {
    const std::size_t n_tiles = tiles_.n_tiles();
    std::vector<char> boundary_tile(n_tiles, 0);
    for (std::size_t h = 0; h < m_.n_halfedges(); ++h)
      if (m_.is_boundary(Halfedge(h))) boundary_tile[static_cast<std::size_t>(tile_[h / 3])] = 1;
    // A tile's own vertices: every face around them is in the tile (on the boundary: boundary vertices only).
    std::vector<Vertex> best(n_tiles);
    std::vector<double> best_d(n_tiles, std::numeric_limits<double>::infinity());
    for (std::size_t vs = 0; vs < m_.n_vertices(); ++vs) {
      const Vertex v(vs);
      const auto around = tiles_around(v);
      if (around.size() != 1) continue;
      const auto t = static_cast<std::size_t>(around[0]);
      if (boundary_tile[t] && !m_.is_boundary(v)) continue;
      const double d = (m_.position(v) - m_.centroid(tiles_.site(TileId(t)))).squaredNorm();
      if (d < best_d[t]) {
        best_d[t] = d;
        best[t] = v;
      }
    }
    for (std::size_t t = 0; t < n_tiles; ++t) {
      if (!best[t].valid())
        throw TopologyError("rough layout: tile " + std::to_string(t) + " (site face " + std::to_string(tiles_.site(TileId(t)).value()) +
                            ") has no vertex of its own to put its corner on" +
                            (boundary_tile[t] ? " on the mesh boundary" : "") + "; the mesh is too coarse for its tiles");
      r.corner_of_tile.push_back(r.layout.add_corner(best[t]));
      blocked_.resize(m_.n_vertices(), 0);
      blocked_[best[t].index()] = 1;
    }
  }

  Vertex corner_vertex(const RoughLayout& r, int tile) const {
    return r.layout.corner(r.corner_of_tile[static_cast<std::size_t>(tile)]).vertex;
  }

  // The mesh-boundary path from `from` to `to` inside tiles a and b, walking with the surface on the left.
  std::vector<Vertex> boundary_walk(Vertex from, Vertex to, int a, int b) const {
    std::vector<Vertex> path = {from};
    Halfedge h = m_.vertex_halfedge(from);
    for (std::size_t step = 0; step < m_.n_halfedges() && m_.is_boundary(h); ++step) {
      const int t = tile_[m_.face(h).index()];
      if (t != a && t != b) return {};
      path.push_back(m_.to_vertex(h));
      if (path.back() == to) return path;
      h = next_boundary_halfedge(m_, h);
    }
    return {};
  }

  std::vector<Vertex> route(Vertex from, Vertex to, int tile, const TilePair& pair) const {
    EdgePathOptions o;
    o.allowed = [&](Halfedge h) {
      const Vertex u = m_.from_vertex(h), v = m_.to_vertex(h);
      for (Vertex w : {u, v})
        if (blocked_[w.index()] && w != from && w != to) return false;
      if (tile_[m_.face(h).index()] == tile) return true;
      return !m_.is_boundary(h) && tile_[m_.face(m_.opposite(h)).index()] == tile;
    };
    auto path = shortest_edge_path(m_, from, to, o);
    if (path.empty())
      throw TopologyError("rough layout: cannot route the curve between the corners of tiles " + std::to_string(pair.first) + " and " +
                          std::to_string(pair.second) + " inside tile " + std::to_string(tile) + " from " + at(m_, from) +
                          " to " + at(m_, to) + " without touching another curve");
    return path;
  }

  void route_curves(RoughLayout& r) {
    // Tile vertices, boundary vertices and the crossing vertices of all chains are reserved.
    for (std::size_t vs = 0; vs < m_.n_vertices(); ++vs) {
      const Vertex v(vs);
      if (m_.is_boundary(v) || tiles_around(v).size() >= 3) blocked_[vs] = 1;
    }
    std::map<TilePair, std::size_t> crossing;  // chain -> index of its crossing vertex (0: cross an edge)
    for (auto& [pair, c] : chains_) {
      if (c.vertices.size() < 3) {
        crossing[pair] = 0;
        continue;
      }
      double total = 0;
      std::vector<double> acc = {0};
      for (std::size_t i = 0; i + 1 < c.vertices.size(); ++i) {
        total += (m_.position(c.vertices[i + 1]) - m_.position(c.vertices[i])).norm();
        acc.push_back(total);
      }
      std::size_t best = 1;
      for (std::size_t i = 1; i + 1 < c.vertices.size(); ++i)
        if (std::abs(acc[i] - total / 2) < std::abs(acc[best] - total / 2)) best = i;
      crossing[pair] = best;
      blocked_[c.vertices[best].index()] = 1;
    }

    // Chains that reach the mesh boundary: the curve is the boundary arc between the two corners.
    for (auto& [pair, c] : chains_) {
      if (!m_.is_boundary(c.vertices.front()) && !m_.is_boundary(c.vertices.back())) continue;
      if (m_.is_boundary(c.vertices.front()) && m_.is_boundary(c.vertices.back()))
        throw TopologyError("rough layout: tiles " + std::to_string(c.a) + " and " + std::to_string(c.b) +
                            " share a boundary that runs from the mesh boundary to the mesh boundary (" +
                            at(m_, c.vertices.front()) + ", " + at(m_, c.vertices.back()) + ")");
      const Vertex ca = corner_vertex(r, c.a), cb = corner_vertex(r, c.b);
      CornerId start = r.corner_of_tile[static_cast<std::size_t>(c.a)], end = r.corner_of_tile[static_cast<std::size_t>(c.b)];
      auto path = boundary_walk(ca, cb, c.a, c.b);
      if (path.empty()) {
        path = boundary_walk(cb, ca, c.a, c.b);
        std::swap(start, end);
      }
      if (path.empty())
        throw TopologyError("rough layout: no boundary arc joins the corners of tiles " + std::to_string(c.a) + " and " +
                            std::to_string(c.b));
      std::vector<SurfacePoint> pts;
      for (Vertex v : path) pts.push_back(SurfacePoint::at_vertex(v));
      c.curve = r.layout.add_curve(start, end, std::move(pts));
    }

    // The others: corner -> crossing inside the first tile, crossing -> corner inside the second.
    for (auto& [pair, c] : chains_) {
      if (c.curve.valid()) continue;
      const Vertex ca = corner_vertex(r, c.a), cb = corner_vertex(r, c.b);
      std::vector<SurfacePoint> pts;
      auto append = [&](const std::vector<Vertex>& part) {
        for (Vertex v : part)
          if (pts.empty() || !pts.back().is_vertex() || pts.back().vertex != v) pts.push_back(SurfacePoint::at_vertex(v));
      };
      const std::size_t ci = crossing[pair];
      if (ci > 0) {
        const Vertex x = c.vertices[ci];
        const auto first = route(ca, x, c.a, pair);
        for (Vertex v : first) blocked_[v.index()] = 1;
        const auto second = route(x, cb, c.b, pair);
        append(first);
        append(second);
      } else {
        // A one-edge boundary: cross it at its midpoint, between the two faces' far vertices.
        const Halfedge h = c.halfedges.front();
        const Vertex wa = m_.to_vertex(m_.next(h)), wb = m_.to_vertex(m_.next(m_.opposite(h)));
        for (Vertex w : {wa, wb})
          if (blocked_[w.index()] && w != ca && w != cb)
            throw TopologyError("rough layout: tiles " + std::to_string(c.a) + " and " + std::to_string(c.b) +
                                " share a single edge whose neighbourhood is taken by other curves (near " + at(m_, w) + ")");
        const auto first = route(ca, wa, c.a, pair);
        for (Vertex v : first) blocked_[v.index()] = 1;
        const auto second = route(wb, cb, c.b, pair);
        append(first);
        pts.push_back(SurfacePoint::on_edge(h, 0.5));
        append(second);
      }
      for (const SurfacePoint& p : pts)
        if (p.is_vertex()) blocked_[p.vertex.index()] = 1;
      c.curve = r.layout.add_curve(r.corner_of_tile[static_cast<std::size_t>(c.a)], r.corner_of_tile[static_cast<std::size_t>(c.b)],
                                   std::move(pts));
    }
  }

  void make_patches(RoughLayout& r) {
    for (std::size_t vs = 0; vs < m_.n_vertices(); ++vs) {
      const Vertex v(vs);
      if (m_.is_boundary(v)) continue;
      const auto around = tiles_around(v);
      if (around.size() < 3) continue;
      if (around.size() > 4)
        throw TopologyError("rough layout: " + std::to_string(around.size()) + " tiles meet at " + at(m_, v) + " (at most 4 allowed)");
      std::vector<PatchSide> sides;
      for (std::size_t i = 0; i < around.size(); ++i) {
        const int ta = around[i], tb = around[(i + 1) % around.size()];
        const auto it = chains_.find({std::min(ta, tb), std::max(ta, tb)});
        if (it == chains_.end() || !it->second.curve.valid())
          throw TopologyError("rough layout: tiles " + std::to_string(ta) + " and " + std::to_string(tb) + " meet at " + at(m_, v) +
                              " but share no curve");
        const CurveId k = it->second.curve;
        sides.push_back({k, r.layout.curve(k).start == r.corner_of_tile[static_cast<std::size_t>(ta)]});
      }
      const PatchId p = r.layout.add_patch(std::move(sides));
      (r.layout.patch(p).is_triangle() ? r.report.triangles : r.report.quads)++;
    }
  }

  void smooth_curves(RoughLayout& r) {
    // The faces of each patch, from the cut of the unsmoothed layout (a base face split by a curve
    // belongs to the patches of all its pieces).
    const CutLayout cut = r.layout.cut();
    std::vector<std::vector<PatchId>> face_patches(m_.n_faces());
    for (std::size_t f = 0; f < cut.mesh.n_faces(); ++f) {
      auto& list = face_patches[cut.face_origin[f].index()];
      if (std::find(list.begin(), list.end(), cut.face_patch[f]) == list.end()) list.push_back(cut.face_patch[f]);
    }
    Occupancy occupancy(m_);
    for (std::size_t k = 0; k < r.layout.curves.size(); ++k) occupancy.add(CurveId(k), r.layout.curves[k].path);
    for (std::size_t ks = 0; ks < r.layout.curves.size(); ++ks) {
      Curve& curve = r.layout.curves[ks];
      if (!curve.alive || curve.on_mesh_boundary()) continue;
      const CurveId k(ks);
      auto fallback = [&](const std::string& why) {
        ++r.report.smoothing_fallbacks;
        r.report.fallback_reasons.push_back("curve " + std::to_string(ks) + ": " + why);
      };
      const Vertex a = r.layout.corner(curve.start).vertex, b = r.layout.corner(curve.end).vertex;
      // C: the path's vertex nearest to half its length.
      double total = 0;
      std::vector<double> acc = {0};
      for (std::size_t i = 0; i + 1 < curve.path.size(); ++i) {
        total += (curve.path[i + 1].position(m_) - curve.path[i].position(m_)).norm();
        acc.push_back(total);
      }
      std::size_t mid = 0;
      for (std::size_t i = 1; i + 1 < curve.path.size(); ++i)
        if (curve.path[i].is_vertex() && (mid == 0 || std::abs(acc[i] - total / 2) < std::abs(acc[mid] - total / 2))) mid = i;
      if (mid == 0) {
        fallback("no middle vertex");
        continue;
      }
      const auto plane = plane_through(m_.position(a), m_.position(b), curve.path[mid].position(m_));
      if (!plane) {
        fallback("its ends and middle are collinear (degenerate plane)");
        continue;
      }
      PlaneWalkOptions o;
      const PatchId left = curve.left, right = curve.right;
      o.allowed = [&](Face f) {
        for (PatchId p : face_patches[f.index()])
          if (p == left || p == right) return true;
        return false;
      };
      const PlaneWalkResult walk = walk_plane(m_, a, b, plane->first, plane->second, o);
      if (!walk.ok()) {
        fallback(walk.failure);
        continue;
      }
      if (occupancy.conflicts(k, walk.points)) {
        fallback("the plane curve meets another curve");
        continue;
      }
      occupancy.remove(k, curve.path);
      curve.path = walk.points;
      occupancy.add(k, curve.path);
      ++r.report.smoothed;
      r.report.smoothed_curves.push_back(k);
    }
  }

  std::shared_ptr<const SurfaceMesh> mesh_ptr_;
  const SurfaceMesh& m_;
  const TilePartition& tiles_;
  const RoughLayoutOptions& options_;
  std::vector<int> tile_;
  std::map<TilePair, Chain> chains_;
  std::vector<char> blocked_;
};

}  // namespace

RoughLayout build_rough_layout(std::shared_ptr<const SurfaceMesh> mesh, const TilePartition& tiles, const RoughLayoutOptions& options) {
  return Builder(std::move(mesh), tiles, options).run();
}

}  // namespace meshfit

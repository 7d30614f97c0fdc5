#include "meshfit/layout/rough_layout.h"

#include <algorithm>
#include <cmath>

#include <limits>
#include <deque>
#include <functional>
#include <map>
#include <queue>
#include <string>
#include <tuple>

#include "meshfit/core/error.h"
#include "meshfit/core/progress.h"
#include "meshfit/layout/detail/disk_embedding.h"
#include "meshfit/mesh/topology.h"
#include "meshfit/layout/cut_mesh.h"
#include "meshfit/layout/plane_walk.h"

namespace meshfit {
namespace {

using TilePair = std::pair<int, int>;  // smaller tile id first

std::string position_text(const Vec3& p) {
  return "(" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " + std::to_string(p.z()) + ")";
}

std::string at(const SurfaceMesh& m, Vertex v) { return "vertex " + std::to_string(v.value()) + " at " + position_text(m.position(v)); }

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
  explicit Occupancy(const SurfaceMesh& m)
      : m_(m), face_segments_(m.n_faces()), vertex_curves_(m.n_vertices()), edge_curves_(m.n_edges(), 0) {}

  void add(CurveId k, const std::vector<SurfacePoint>& path) { visit(k, path, true); }
  bool vertex_taken(Vertex v) const { return !vertex_curves_[v.index()].empty(); }
  //! Some curve runs along the edge or crosses it.
  bool edge_taken(Edge e) const { return edge_curves_[e.index()] > 0; }
  void remove(CurveId k, const std::vector<SurfacePoint>& path) { visit(k, path, false); }

  // Whether the segment p-q (consecutive points of a curve whose end corners are ca and cb) touches
  // or crosses a segment of another curve than k.
  bool segment_conflicts(CurveId k, const SurfacePoint& x, const SurfacePoint& y, Vertex ca, Vertex cb) const {
    if (n_segments_ == 0) return false;
    thread_local std::vector<Face> faces;
    segment_faces(x, y, faces);
    auto shared_corner = [&](const SurfacePoint& pt) { return pt.is_vertex() && (pt.vertex == ca || pt.vertex == cb); };
    for (Face f : faces) {
      const double p = param(f, x), q = param(f, y);
      for (const Segment& s : face_segments_[f.index()]) {
        if (s.curve == k) continue;
        // Touching at a shared end corner is allowed; anywhere else it is not.
        const bool touch_p = (p == s.p || p == s.q) && !shared_corner(x);
        const bool touch_q = (q == s.p || q == s.q) && !shared_corner(y);
        if (touch_p || touch_q || interleaved(p, q, s.p, s.q)) return true;
      }
    }
    return false;
  }

  // Whether `path` (for curve k, ends at corners) touches or crosses any other curve.
  bool conflicts(CurveId k, const std::vector<SurfacePoint>& path) const {
    const Vertex a = path.front().vertex, b = path.back().vertex;
    for (std::size_t i = 1; i + 1 < path.size(); ++i)
      if (path[i].is_vertex())
        for (CurveId other : vertex_curves_[path[i].vertex.index()])
          if (other != k) return true;
    for (std::size_t i = 0; i + 1 < path.size(); ++i)
      if (segment_conflicts(k, path[i], path[i + 1], a, b)) return true;
    return false;
  }

  //! Faces in which the segment between two consecutive path points lies (two along an interior edge).
  void segment_faces(const SurfacePoint& x, const SurfacePoint& y, std::vector<Face>& out) const {
    out.clear();
    thread_local std::vector<Face> fx, fy;
    faces_containing(m_, x, fx);
    faces_containing(m_, y, fy);
    for (Face f : fx)
      if (std::find(fy.begin(), fy.end(), f) != fy.end()) out.push_back(f);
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

  void visit(CurveId k, const std::vector<SurfacePoint>& path, bool add) {
    for (const SurfacePoint& pt : path)
      if (pt.is_vertex()) {
        auto& list = vertex_curves_[pt.vertex.index()];
        if (add) list.push_back(k);
        else list.erase(std::remove(list.begin(), list.end(), k), list.end());
      }
    for (std::size_t i = 0; i < path.size(); ++i) {
      if (!path[i].is_vertex()) edge_curves_[m_.edge(path[i].halfedge).index()] += add ? 1 : -1;
      if (i + 1 < path.size() && path[i].is_vertex() && path[i + 1].is_vertex()) {
        // Along an edge between two vertices.
        m_.for_each_outgoing(path[i].vertex, [&](Halfedge h) {
          if (m_.to_vertex(h) == path[i + 1].vertex) edge_curves_[m_.edge(h).index()] += add ? 1 : -1;
        });
        m_.for_each_outgoing(path[i + 1].vertex, [&](Halfedge h) {
          if (m_.to_vertex(h) == path[i].vertex && m_.is_boundary(h)) edge_curves_[m_.edge(h).index()] += add ? 1 : -1;
        });
      }
    }
    std::vector<Face> faces;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      segment_faces(path[i], path[i + 1], faces);
      for (Face f : faces) {
        auto& list = face_segments_[f.index()];
        const std::size_t before = list.size();
        if (add) list.push_back({k, param(f, path[i]), param(f, path[i + 1])});
        else list.erase(std::remove_if(list.begin(), list.end(), [&](const Segment& s) { return s.curve == k; }), list.end());
        n_segments_ += list.size() - before;
      }
    }
  }

  const SurfaceMesh& m_;
  std::vector<std::vector<Segment>> face_segments_;
  std::vector<std::vector<CurveId>> vertex_curves_;
  std::vector<int> edge_curves_;  // curves along or across each edge
  std::size_t n_segments_ = 0;    // in all faces
};

class Builder {
 public:
  Builder(std::shared_ptr<const SurfaceMesh> mesh, const TilePartition& tiles, const RoughLayoutOptions& options)
      : mesh_ptr_(std::move(mesh)), m_(*mesh_ptr_), tiles_(tiles), options_(options), progress_(options.progress) {}

  RoughLayout run() {
    RoughLayout r{PatchLayout(mesh_ptr_), {}, {}};
    tile_.resize(m_.n_faces());
    for (std::size_t f = 0; f < m_.n_faces(); ++f) tile_[f] = tiles_.tile_of_face[f].value();
    n_around_.resize(m_.n_vertices());
    for (std::size_t v = 0; v < m_.n_vertices(); ++v) n_around_[v] = tiles_around(Vertex(v)).size();
    progress_.report(0.0);
    collect_chains();
    place_corners(r);
    progress_.report(0.1);
    route_curves(r, progress_.sub(0.1, 0.45));
    make_patches(r);
    r.layout.update_wings();
    progress_.report(0.45);
    if (options_.smooth) smooth_curves(r, progress_.sub(0.45, 1.0));
    r.report.curves = r.layout.n_alive_curves();
    progress_.report(1.0);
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
    owner_.assign(m_.n_vertices(), -1);
    for (std::size_t vs = 0; vs < m_.n_vertices(); ++vs) {
      const Vertex v(vs);
      if (n_around_[vs] != 1) continue;
      const int tile = tile_[m_.face(m_.vertex_halfedge(v)).index()];
      owner_[vs] = tile;
      const auto t = static_cast<std::size_t>(tile);
      if (boundary_tile[t] && !m_.is_boundary(v)) continue;
      const double d = (m_.position(v) - m_.centroid(tiles_.site(TileId(t)))).squaredNorm();
      if (d < best_d[t]) {
        best_d[t] = d;
        best[t] = v;
      }
    }
    // A tile too thin to own a vertex: its corner goes on its boundary, at a vertex where exactly two
    // tiles meet (inside a chain, off the mesh boundary), nearest its site.
    std::vector<int> chosen_for(m_.n_vertices(), -1);  // the tile a boundary vertex is the corner of
    for (std::size_t vs = 0; vs < m_.n_vertices(); ++vs) {
      const Vertex v(vs);
      if (m_.is_boundary(v) || n_around_[vs] != 2) continue;
      for (int t : tiles_around(v)) {
        const auto ts = static_cast<std::size_t>(t);
        if (best[ts].valid() && owner_[best[ts].index()] == t) continue;
        if (boundary_tile[ts]) continue;  // its corner must be on the mesh boundary, for the boundary arcs
        const double d = (m_.position(v) - m_.centroid(tiles_.site(TileId(ts)))).squaredNorm();
        if (chosen_for[vs] < 0 && d < best_d[ts]) {
          if (best[ts].valid()) chosen_for[best[ts].index()] = -1;
          best_d[ts] = d;
          best[ts] = v;
          chosen_for[vs] = t;
        }
      }
    }
    // A corner placed for a vertex (on a crease) sits on it when its tile owns it.
    for (std::size_t t = 0; t < n_tiles; ++t) {
      const Vertex v = tiles_.corners[t].vertex;
      if (!v.valid() || v.index() >= m_.n_vertices() || owner_[v.index()] != static_cast<int>(t)) continue;
      if (boundary_tile[t] && !m_.is_boundary(v)) continue;
      best[t] = v;
    }
    // Every tile without a place for its corner is reported at once, so one refinement fixes them all.
    std::vector<Face> stuck;
    std::string first;
    for (std::size_t t = 0; t < n_tiles; ++t)
      if (!best[t].valid()) {
        if (stuck.empty())
          first = "tile " + std::to_string(t) + " (site face " + std::to_string(tiles_.site(TileId(t)).value()) + " at " +
                  position_text(m_.centroid(tiles_.site(TileId(t)))) + ")" +
                  (boundary_tile[t] ? " on the mesh boundary" : "");
        stuck.push_back(tiles_.site(TileId(t)));
      }
    if (!stuck.empty()) {
      // A boundary tile's corner goes on a boundary vertex of its own: splitting its boundary edges
      // gives it one without changing any tile.
      std::vector<Face> split;
      for (std::size_t h = 0; h < m_.n_halfedges(); ++h)
        if (m_.is_boundary(Halfedge(h)) && !best[static_cast<std::size_t>(tile_[h / 3])].valid()) split.push_back(Face(h / 3));
      throw RoughLayoutError("rough layout: " + std::to_string(stuck.size()) + " tiles have no vertex to put their corner on (first: " +
                                 first + "); the mesh is too coarse for its tiles",
                             stuck, {}, std::move(split));
    }
    for (std::size_t t = 0; t < n_tiles; ++t) {
      r.corner_of_tile.push_back(r.layout.add_corner(best[t]));
    }
  }

  Vertex corner_vertex(const RoughLayout& r, int tile) const {
    return r.layout.corner(r.corner_of_tile[static_cast<std::size_t>(tile)]).point.vertex;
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

  // The shortest path from corner ca to corner cb through faces of tiles a and b, in the graph of
  // mesh vertices and edge midpoints (two nodes are joined when they lie on a common face), so a
  // path can cross a face where a path along edges would have to touch a crowded vertex. It avoids
  // reserved vertices (tile vertices, the mesh boundary, other corners) and, with `occupancy`,
  // every point and segment of the curves placed so far. Empty when there is no such path.
  std::vector<SurfacePoint> route(Vertex ca, Vertex cb, int a, int b, const Occupancy* occupancy, CurveId k) const {
    return route_nodes(ca.index(), cb.index(), a, b, occupancy, k, ca, cb);
  }

  std::size_t node_of(const SurfacePoint& p) const {
    return p.is_vertex() ? p.vertex.index() : m_.n_vertices() + m_.edge(p.halfedge).index();
  }

  // A* from node `from` to node `to` (vertex i is node i, the midpoint of edge e is node #V + e)
  // through faces of tiles a and b; `ca` and `cb` are the curve's ends, allowed to touch other curves.
  std::vector<SurfacePoint> route_nodes(std::size_t from, std::size_t to, int a, int b, const Occupancy* occupancy, CurveId k, Vertex ca,
                                        Vertex cb) const {
    const std::size_t nv = m_.n_vertices(), nn = nv + m_.n_edges();
    auto point = [&](std::size_t n) {
      return n < nv ? SurfacePoint::at_vertex(Vertex(n)) : SurfacePoint::on_edge(m_.halfedge(Edge(n - nv)), 0.5);
    };
    auto node_ok = [&](std::size_t n) {
      if (n == from || n == to) return true;
      if (n < nv) return !reserved_[n] && !(occupancy && occupancy->vertex_taken(Vertex(n)));
      return !m_.is_boundary(Edge(n - nv)) && !reserved_midpoint_[n - nv];
    };
    const double inf = std::numeric_limits<double>::infinity();
    if (dist_.size() != nn) {
      dist_.assign(nn, inf);
      parent_.assign(nn, -1);
    }
    for (std::size_t n : touched_) {
      dist_[n] = inf;
      parent_[n] = -1;
    }
    touched_.clear();
    const Vec3 goal = point(to).position(m_);
    // (distance + remaining straight-line distance, node), and the node's distance when queued: an
    // entry whose node has since been queued nearer is stale and skipped (expanding it again, as
    // before, relaxed nothing: its nearer entry, with the smaller key, was expanded first).
    struct Item {
      double key;
      std::size_t node;
      double dist;
      bool operator>(const Item& o) const { return key != o.key ? key > o.key : node > o.node; }
    };
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    dist_[from] = 0;
    touched_.push_back(from);
    queue.push({(point(from).position(m_) - goal).norm(), from, 0.0});
    std::vector<std::size_t> next;
    while (!queue.empty()) {
      const Item top = queue.top();
      queue.pop();
      const std::size_t u = top.node;
      if (u == to) break;
      if (top.dist != dist_[u]) continue;
      const double d = dist_[u];
      // Nodes sharing a face with u: the face's vertices and edge midpoints.
      next.clear();
      auto add_face = [&](Face f) {
        const int t = tile_[f.index()];
        if (t != a && t != b) return;
        for (int i = 0; i < 3; ++i) {
          const Halfedge h = m_.halfedge(f, i);
          next.push_back(m_.from_vertex(h).index());
          next.push_back(nv + m_.edge(h).index());
        }
      };
      if (u < nv) {
        m_.for_each_outgoing(Vertex(u), [&](Halfedge h) { add_face(m_.face(h)); });
      } else {
        const Halfedge h = m_.halfedge(Edge(u - nv));
        add_face(m_.face(h));
        if (!m_.is_boundary(h)) add_face(m_.face(m_.opposite(h)));
      }
      const SurfacePoint pu = point(u);
      const Vec3 xu = pu.position(m_);
      for (std::size_t w : next) {
        if (w == u || !node_ok(w)) continue;
        if (u < nv && w < nv) continue;  // vertex to vertex goes through the edge's midpoint
        const SurfacePoint pw = point(w);
        const Vec3 xw = pw.position(m_);
        const double nd = d + (xw - xu).norm();
        if (!(nd < dist_[w])) continue;
        if (occupancy && occupancy->segment_conflicts(k, pu, pw, ca, cb)) continue;
        if (!std::isfinite(dist_[w])) touched_.push_back(w);
        dist_[w] = nd;
        parent_[w] = static_cast<std::int64_t>(u);
        queue.push({nd + (xw - goal).norm(), w, nd});
      }
    }
    if (!std::isfinite(dist_[to])) return {};
    std::vector<SurfacePoint> path;
    for (std::int64_t n = static_cast<std::int64_t>(to); n >= 0; n = parent_[static_cast<std::size_t>(n)]) {
      path.push_back(point(static_cast<std::size_t>(n)));
      if (static_cast<std::size_t>(n) == from) break;
    }
    std::reverse(path.begin(), path.end());
    return path;
  }

  // Planes to smooth a curve with, best first: the paper's (Fig. 2), through the curve's ends and
  // its middle point; then the normal section through the ends, containing the mean surface normal
  // there, which leaves a corner closer to the surface's own direction towards the other end.
  std::vector<std::pair<Vec3, Vec3>> smoothing_planes(const std::vector<SurfacePoint>& path, std::string& failure) const {
    std::vector<std::pair<Vec3, Vec3>> planes;
    const Vec3 a = path.front().position(m_), b = path.back().position(m_);
    if (path.size() >= 3) {
      double total = 0;
      std::vector<double> acc = {0};
      for (std::size_t i = 0; i + 1 < path.size(); ++i) {
        total += (path[i + 1].position(m_) - path[i].position(m_)).norm();
        acc.push_back(total);
      }
      std::size_t mid = 1;
      for (std::size_t i = 1; i + 1 < path.size(); ++i)
        if (std::abs(acc[i] - total / 2) < std::abs(acc[mid] - total / 2)) mid = i;
      if (const auto plane = plane_through(a, b, path[mid].position(m_))) planes.push_back(*plane);
      else failure = "its ends and middle are collinear (degenerate plane)";
    } else {
      failure = "no middle point";
    }
    Vec3 normal = Vec3::Zero();
    for (const SurfacePoint& end : {path.front(), path.back()})
      m_.for_each_outgoing(end.vertex, [&](Halfedge h) {
        const Vec3 p0 = m_.position(m_.from_vertex(h));
        normal += (m_.position(m_.to_vertex(h)) - p0).cross(m_.position(m_.to_vertex(m_.next(h))) - p0);
      });
    if (const auto plane = plane_through(a, b, a + normal.normalized() * (b - a).norm())) planes.push_back(*plane);
    return planes;
  }

  // The straight segment from the corner's image to the crossing's image in the tile's embedding,
  // traced back onto the mesh. Radii of one tile share only the corner: straight segments from one
  // point to distinct points of a convex domain's boundary do not meet elsewhere.
  std::vector<SurfacePoint> trace_radius(const detail::DiskEmbedding& embedding, int tile, Vertex corner, const SurfacePoint& crossing) const {
    return embedding.trace(corner, crossing, [&](Face f) { return tile_[f.index()] == tile; });
  }

  // Interior curves as two radii: corner a to the chain's crossing inside tile a, and the crossing to
  // corner b inside tile b. A tile's radii are first searched (A*, avoiding everything placed), and
  // where that gets stuck traced straight in the tile's Tutte embedding. Chains whose radii cannot be
  // placed are left without a curve (the caller routes them as a whole).
  void route_radii(RoughLayout& r, std::map<TilePair, std::vector<SurfacePoint>>& curves, Occupancy& occupancy,
                   const ProgressSpan& progress) {
    std::map<TilePair, SurfacePoint> crossing;
    std::vector<std::vector<TilePair>> chains_of_tile(tiles_.n_tiles());
    for (auto& [pair, c] : chains_) {
      if (c.curve.valid()) continue;
      // The chain's middle vertex, or the middle of its middle edge when that vertex is reserved.
      const std::size_t mid = c.vertices.size() / 2;
      if (c.vertices.size() >= 3 && !reserved_[c.vertices[mid].index()]) crossing[pair] = SurfacePoint::at_vertex(c.vertices[mid]);
      else crossing[pair] = SurfacePoint::on_edge(c.halfedges[std::min(mid, c.halfedges.size() - 1)], 0.5);
      chains_of_tile[static_cast<std::size_t>(c.a)].push_back(pair);
      chains_of_tile[static_cast<std::size_t>(c.b)].push_back(pair);
    }
    std::vector<std::vector<Face>> faces_of_tile(tiles_.n_tiles());
    for (std::size_t f = 0; f < m_.n_faces(); ++f) faces_of_tile[static_cast<std::size_t>(tile_[f])].push_back(Face(f));
    // Crossings belong to their own curve only.
    reserved_midpoint_.assign(m_.n_edges(), 0);
    for (const auto& [pair, x] : crossing) {
      if (x.is_vertex()) reserved_[x.vertex.index()] = 1;
      else reserved_midpoint_[m_.edge(x.halfedge).index()] = 1;
    }
    std::map<std::pair<TilePair, int>, std::vector<SurfacePoint>> radii;  // (chain, tile) -> corner ... crossing
    std::map<TilePair, std::size_t> pair_index;
    for (const auto& [pair, x] : crossing) pair_index.emplace(pair, pair_index.size());
    auto radius_id = [&](const TilePair& pair, int t) {
      return CurveId(r.layout.curves().size() + 2 * pair_index[pair] + (t == pair.first ? 0 : 1));
    };
    // First the shortest radii in each tile, one after the other (cheap: A* towards the crossing).
    std::vector<std::size_t> to_embed;
    for (std::size_t t = 0; t < tiles_.n_tiles(); ++t) {
      const int ti = static_cast<int>(t);
      const Vertex corner = corner_vertex(r, ti);
      auto order = chains_of_tile[t];
      std::stable_sort(order.begin(), order.end(), [&](const TilePair& x, const TilePair& y) {
        return (crossing[x].position(m_) - m_.position(corner)).squaredNorm() < (crossing[y].position(m_) - m_.position(corner)).squaredNorm();
      });
      bool ok = true;
      for (const TilePair& pair : order) {
        const SurfacePoint& x = crossing[pair];
        auto path = route_nodes(corner.index(), node_of(x), ti, ti, &occupancy, radius_id(pair, ti), corner,
                                x.is_vertex() ? x.vertex : Vertex());
        if (path.empty()) {
          ok = false;
          break;
        }
        occupancy.add(radius_id(pair, ti), path);
        radii[{pair, ti}] = std::move(path);
      }
      progress.report(0.8 * static_cast<double>(t + 1) / static_cast<double>(tiles_.n_tiles()));
      if (ok) continue;
      for (const TilePair& pair : chains_of_tile[t]) {
        auto it = radii.find({pair, ti});
        if (it == radii.end()) continue;
        occupancy.remove(radius_id(pair, ti), it->second);
        radii.erase(it);
      }
      to_embed.push_back(t);
    }
    r.report.embedded_tiles = to_embed.size();
    // Where that fails, straight radii in the tile's Tutte embedding, which cannot meet.
    detail::DiskEmbedding embedding(m_);
    for (std::size_t i = 0; i < to_embed.size(); ++i) {
      progress.report(0.8 + 0.2 * static_cast<double>(i) / static_cast<double>(to_embed.size()));
      const std::size_t t = to_embed[i];
      const int ti = static_cast<int>(t);
      if (!embedding.embed(faces_of_tile[t], [&](Face f) { return tile_[f.index()] == ti; })) continue;
      const Vertex corner = corner_vertex(r, ti);
      for (const TilePair& pair : chains_of_tile[t]) {
        auto path = snap_path(m_, trace_radius(embedding, ti, corner, crossing[pair]), CutOptions{}.snap_fraction);
        if (path.empty() || occupancy.conflicts(radius_id(pair, ti), path)) continue;
        occupancy.add(radius_id(pair, ti), path);
        radii[{pair, ti}] = std::move(path);
      }
    }
    // The radii go: the curves made of them are added by the caller.
    for (const auto& [key, path] : radii) occupancy.remove(radius_id(key.first, key.second), path);
    for (auto& [pair, x] : crossing) {
      auto ia = radii.find({pair, pair.first}), ib = radii.find({pair, pair.second});
      if (ia == radii.end() || ib == radii.end()) continue;
      std::vector<SurfacePoint> path = ia->second;
      for (auto it = ib->second.rbegin() + 1; it != ib->second.rend(); ++it) path.push_back(*it);
      // Judged and kept as the cut will make it (edge points next to a vertex move onto it).
      curves[pair] = snap_path(m_, path, CutOptions{}.snap_fraction);
    }
  }

  void route_curves(RoughLayout& r, const ProgressSpan& progress) {
    // Tile vertices and the mesh boundary are reserved: curves inside the mesh must not touch them.
    reserved_.assign(m_.n_vertices(), 0);
    for (std::size_t vs = 0; vs < m_.n_vertices(); ++vs) {
      const Vertex v(vs);
      if (m_.is_boundary(v) || n_around_[vs] >= 3) reserved_[vs] = 1;
    }
    for (const LayoutCorner& c : r.layout.corners()) reserved_[c.point.vertex.index()] = 1;
    Occupancy occupancy(m_);

    // Chains that reach the mesh boundary: the curve is the boundary arc between the two corners.
    for (auto& [pair, c] : chains_) {
      if (!m_.is_boundary(c.vertices.front()) && !m_.is_boundary(c.vertices.back())) continue;
      if (m_.is_boundary(c.vertices.front()) && m_.is_boundary(c.vertices.back()))
        throw RoughLayoutError("rough layout: tiles " + std::to_string(c.a) + " and " + std::to_string(c.b) +
                                   " share a boundary that runs from the mesh boundary to the mesh boundary (" + at(m_, c.vertices.front()) +
                                   ", " + at(m_, c.vertices.back()) + ")",
                               {}, c.vertices);
      const Vertex ca = corner_vertex(r, c.a), cb = corner_vertex(r, c.b);
      CornerId start = r.corner_of_tile[static_cast<std::size_t>(c.a)], end = r.corner_of_tile[static_cast<std::size_t>(c.b)];
      auto path = boundary_walk(ca, cb, c.a, c.b);
      if (path.empty()) {
        path = boundary_walk(cb, ca, c.a, c.b);
        std::swap(start, end);
      }
      if (path.empty()) {
        std::vector<Vertex> where = c.vertices;
        where.push_back(ca);
        where.push_back(cb);
        throw RoughLayoutError("rough layout: no boundary arc joins the corners of tiles " + std::to_string(c.a) + " and " +
                                   std::to_string(c.b) + " (" + at(m_, ca) + ", " + at(m_, cb) + ")",
                               {tiles_.site(TileId(static_cast<std::size_t>(c.a))), tiles_.site(TileId(static_cast<std::size_t>(c.b)))},
                               std::move(where));
      }
      std::vector<SurfacePoint> pts;
      for (Vertex v : path) pts.push_back(SurfacePoint::at_vertex(v));
      c.curve = r.layout.add_curve(start, end, std::move(pts));
      occupancy.add(c.curve, r.layout.curve(c.curve).path);
    }

    // Interior chains: the shortest path from corner to corner inside the two tiles that touches no
    // curve placed before it (the paper's rough curve). Inside a tile these paths are radii from its
    // corner to its boundary. When one cannot be placed, the curves already placed at its two
    // corners are taken out and placed again after it (rip-up and reroute), a bounded number of times.
    std::map<TilePair, std::vector<SurfacePoint>> embedded;
    route_radii(r, embedded, occupancy, progress.sub(0.0, 0.8));
    std::vector<TilePair> pairs;
    for (auto& [pair, c] : chains_)
      if (!c.curve.valid()) pairs.push_back(pair);
    const std::size_t base_id = r.layout.curves().size();
    std::vector<std::vector<SurfacePoint>> paths(pairs.size());
    std::deque<std::size_t> todo;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      auto it = embedded.find(pairs[i]);
      if (it != embedded.end() && !occupancy.conflicts(CurveId(base_id + i), it->second)) {
        paths[i] = std::move(it->second);
        occupancy.add(CurveId(base_id + i), paths[i]);
      } else {
        todo.push_back(i);
        ++r.report.routed_by_search;
      }
    }
    const std::size_t max_attempts = 10 * pairs.size() + 20;
    std::size_t attempts = 0;
    // Progress: the share of the curves to route whole that have a path (rip-up takes some back).
    const ProgressSpan whole = progress.sub(0.8, 1.0);
    const std::size_t to_route = todo.size();
    while (!todo.empty()) {
      const std::size_t i = todo.front();
      todo.pop_front();
      const Chain& c = chains_[pairs[i]];
      const Vertex ca = corner_vertex(r, c.a), cb = corner_vertex(r, c.b);
      paths[i] = route(ca, cb, c.a, c.b, &occupancy, CurveId(base_id + i));
      if (!paths[i].empty()) {
        occupancy.add(CurveId(base_id + i), paths[i]);
        whole.report(1.0 - static_cast<double>(todo.size()) / static_cast<double>(to_route));
        continue;
      }
      std::vector<std::size_t> ripped;
      for (std::size_t j = 0; j < pairs.size(); ++j) {
        if (paths[j].empty()) continue;
        const Vertex ja = paths[j].front().vertex, jb = paths[j].back().vertex;
        if (ja == ca || ja == cb || jb == ca || jb == cb) ripped.push_back(j);
      }
      if (ripped.empty() || ++attempts > max_attempts)
        throw RoughLayoutError("rough layout: cannot route the curve between the corners of tiles " + std::to_string(c.a) + " and " +
                                   std::to_string(c.b) + " (" + at(m_, ca) + ", " + at(m_, cb) + ") without touching another curve",
                               {}, {ca, cb});
      for (std::size_t j : ripped) {
        occupancy.remove(CurveId(base_id + j), paths[j]);
        paths[j].clear();
        todo.push_back(j);
      }
      todo.push_front(i);
    }
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      Chain& c = chains_[pairs[i]];
      c.curve = r.layout.add_curve(r.corner_of_tile[static_cast<std::size_t>(c.a)], r.corner_of_tile[static_cast<std::size_t>(c.b)],
                                   std::move(paths[i]));
    }
  }

  // Smoothing (Fig. 2): each interior curve is replaced by the plane through its ends and its middle
  // point, walked inside the two patches it separates, unless the plane curve leaves them, is
  // degenerate or meets another curve. Since every other curve stays where it is or moves only
  // inside its own two patches, the layout stays valid.
  // Whether no point of the path (snapped, as the cut will use it) comes twice: snapping can move
  // two edge points apart along the walk onto one vertex.
  bool visits_each_point_once(const std::vector<SurfacePoint>& path) const {
    std::vector<std::tuple<std::int32_t, std::int32_t, double>> keys;
    keys.reserve(path.size());
    for (const SurfacePoint& p : path) {
      const SurfacePoint c = canonical_point(m_, p);
      keys.emplace_back(c.vertex.value(), c.halfedge.value(), c.t);
    }
    std::sort(keys.begin(), keys.end());
    return std::adjacent_find(keys.begin(), keys.end()) == keys.end();
  }

  void smooth_curves(RoughLayout& r, const ProgressSpan& progress) {
    const CutLayout cut = r.layout.cut();
    progress.report(0.6);
    std::vector<std::vector<PatchId>> face_patches(m_.n_faces());
    for (std::size_t f = 0; f < cut.mesh.n_faces(); ++f) {
      auto& list = face_patches[cut.face_origin[f].index()];
      if (std::find(list.begin(), list.end(), cut.face_patch[f]) == list.end()) list.push_back(cut.face_patch[f]);
    }
    Occupancy occupancy(m_);
    for (std::size_t k = 0; k < r.layout.curves().size(); ++k) occupancy.add(CurveId(k), r.layout.curves()[k].path);
    for (std::size_t ks = 0; ks < r.layout.curves().size(); ++ks) {
      progress.report(0.6 + 0.4 * static_cast<double>(ks) / static_cast<double>(r.layout.curves().size()));
      const Curve& curve = r.layout.curves()[ks];
      if (!curve.alive || curve.on_mesh_boundary()) continue;
      const CurveId k(ks);
      const PatchId left = curve.left, right = curve.right;
      auto allowed = [&](Face f) {
        for (PatchId p : face_patches[f.index()])
          if (p == left || p == right) return true;
        return false;
      };
      auto length = [&](const std::vector<SurfacePoint>& path) {
        double l = 0;
        for (std::size_t i = 0; i + 1 < path.size(); ++i) l += (path[i + 1].position(m_) - path[i].position(m_)).norm();
        return l;
      };
      const double rough_length = length(curve.path);
      // The first plane whose curve stays in the two patches, meets no other curve and is not much longer.
      std::string failure;
      const auto planes = smoothing_planes(curve.path, failure);
      PlaneWalkResult walk;
      for (const auto& [origin, normal] : planes) {
        PlaneWalkOptions o;
        o.allowed = allowed;
        PlaneWalkResult candidate = walk_plane(m_, curve.path.front().vertex, curve.path.back().vertex, origin, normal, o);
        std::string why = candidate.failure;
        // Judged as the cut will make it (edge points next to a vertex move onto it).
        if (candidate.ok()) candidate.points = snap_path(m_, candidate.points, CutOptions{}.snap_fraction);
        if (candidate.ok() && !visits_each_point_once(candidate.points)) why = "the plane curve passes a point twice";
        if (why.empty() && candidate.ok() && occupancy.conflicts(k, candidate.points)) why = "the plane curve meets another curve";
        if (why.empty() && length(candidate.points) > options_.max_length_ratio * rough_length)
          why = "the plane curve is more than " + std::to_string(options_.max_length_ratio) + " times as long as the shortest path";
        if (why.empty()) {
          walk = std::move(candidate);
          break;
        }
        if (failure.empty()) failure = why;
      }
      if (!walk.ok()) {
        ++r.report.smoothing_fallbacks;
        r.report.fallback_reasons.push_back("curve " + std::to_string(ks) + ": " + (failure.empty() ? "no plane" : failure));
        continue;
      }
      occupancy.remove(k, curve.path);
      r.layout.set_path(k, walk.points);
      occupancy.add(k, curve.path);
      ++r.report.smoothed;
      r.report.smoothed_curves.push_back(k);
      r.report.length_ratios.push_back(length(curve.path) / rough_length);
    }
  }

  void make_patches(RoughLayout& r) {
    for (std::size_t vs = 0; vs < m_.n_vertices(); ++vs) {
      const Vertex v(vs);
      if (m_.is_boundary(v) || n_around_[vs] < 3) continue;
      const auto around = tiles_around(v);
      if (around.size() > 4)
        throw RoughLayoutError("rough layout: " + std::to_string(around.size()) + " tiles meet at " + at(m_, v) + " (at most 4 allowed)", {},
                               {v});
      std::vector<PatchSide> sides;
      for (std::size_t i = 0; i < around.size(); ++i) {
        const int ta = around[i], tb = around[(i + 1) % around.size()];
        const auto it = chains_.find({std::min(ta, tb), std::max(ta, tb)});
        if (it == chains_.end() || !it->second.curve.valid())
          throw RoughLayoutError("rough layout: tiles " + std::to_string(ta) + " and " + std::to_string(tb) + " meet at " + at(m_, v) +
                                     " but share no curve",
                                 {}, {v});
        const CurveId k = it->second.curve;
        sides.push_back({k, r.layout.curve(k).start == r.corner_of_tile[static_cast<std::size_t>(ta)]});
      }
      const PatchId p = r.layout.add_patch(std::move(sides));
      (r.layout.patch(p).is_triangle() ? r.report.triangles : r.report.quads)++;
    }
  }

  std::shared_ptr<const SurfaceMesh> mesh_ptr_;
  const SurfaceMesh& m_;
  const TilePartition& tiles_;
  const RoughLayoutOptions& options_;
  ProgressSpan progress_;  // see RoughLayoutOptions::progress for the shares
  std::vector<int> tile_;
  std::map<TilePair, Chain> chains_;
  std::vector<char> reserved_;
  std::vector<int> owner_;
  std::vector<std::size_t> n_around_;  // per vertex, how many tiles meet there (a split fan counts twice)
  std::vector<char> reserved_midpoint_;  // per edge, its midpoint is a crossing
  // Search state reused between routes (only the touched entries are reset).
  mutable std::vector<double> dist_;
  mutable std::vector<std::int64_t> parent_;
  mutable std::vector<std::size_t> touched_;  // per vertex, the tile all its faces are in, or -1
};

}  // namespace

RoughLayout build_rough_layout(std::shared_ptr<const SurfaceMesh> mesh, const TilePartition& tiles, const RoughLayoutOptions& options) {
  return Builder(std::move(mesh), tiles, options).run();
}

}  // namespace meshfit

#include "meshfit/segmentation/validate_tiles.h"

#include <algorithm>
#include <map>
#include <numeric>
#include <sstream>

#include "meshfit/core/union_find.h"
#include "meshfit/mesh/topology.h"

namespace meshfit {

std::string TileValidation::summary() const {
  std::ostringstream s;
  for (const auto& v : violations) s << v.kind << ": " << v.message << "\n";
  if (n_violations > violations.size()) s << "(" << n_violations - violations.size() << " more)\n";
  return s.str();
}

namespace {

class Validator {
 public:
  Validator(const SurfaceMesh& mesh, const TilePartition& p, std::size_t max_reported)
      : mesh_(mesh), p_(p), max_reported_(max_reported) {}

  TileValidation run();

 private:
  void report(const std::string& kind, const std::string& message, Vertex v = Vertex(), Face f = Face()) {
    ++result_.n_violations;
    if (++count_[kind] <= max_reported_) result_.violations.push_back({kind, message, v, f});
  }
  Face site_of(std::size_t t) const {
    const Face f = t < p_.corners.size() ? p_.corners[t].face : Face();
    return f.valid() && f.index() < mesh_.n_faces() ? f : Face();
  }
  std::int32_t tile(std::size_t f) const { return p_.tile_of_face[f].value(); }
  std::string vertex_text(Vertex v) const {
    std::ostringstream s;
    const Vec3& x = mesh_.position(v);
    s << "vertex " << v.value() << " (" << x.x() << ", " << x.y() << ", " << x.z() << ")";
    return s.str();
  }

  const SurfaceMesh& mesh_;
  const TilePartition& p_;
  std::size_t max_reported_;
  TileValidation result_;
  std::map<std::string, std::size_t> count_;
};

TileValidation Validator::run() {
  const std::size_t nf = mesh_.n_faces(), nt = p_.n_tiles();
  // Every face in exactly one tile, sites in their own tiles.
  if (p_.tile_of_face.size() != nf) {
    report("face_count", std::to_string(p_.tile_of_face.size()) + " tile ids for " + std::to_string(nf) + " faces");
    return result_;
  }
  bool ids_ok = true;
  for (std::size_t f = 0; f < nf; ++f)
    if (tile(f) < 0 || static_cast<std::size_t>(tile(f)) >= nt) {
      report("tile_id", "face " + std::to_string(f) + " has tile " + std::to_string(tile(f)) + " of " + std::to_string(nt));
      ids_ok = false;
    }
  if (!ids_ok) return result_;
  for (std::size_t t = 0; t < nt; ++t) {
    const Face s = p_.corners[t].face;
    if (!s.valid() || s.index() >= nf)
      report("site", "tile " + std::to_string(t) + " has site face " + std::to_string(s.value()));
    else if (static_cast<std::size_t>(tile(s.index())) != t)
      report("site", "site face " + std::to_string(s.value()) + " of tile " + std::to_string(t) + " is in tile " +
                         std::to_string(tile(s.index())));
  }

  // Faces per tile and connectivity through shared edges inside the tile.
  std::vector<long> n_f(nt, 0), n_e(nt, 0), n_v(nt, 0);
  UnionFind faces(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    ++n_f[static_cast<std::size_t>(tile(f))];
    for (int i = 0; i < 3; ++i) {
      const Face g = mesh_.adjacent_face(Face(f), i);
      if (g.valid() && tile(g.index()) == tile(f)) faces.unite(static_cast<std::int32_t>(f), g.value());
    }
  }
  std::vector<std::int32_t> root(nt, -1);
  std::vector<char> disconnected(nt, 0);
  for (std::size_t f = 0; f < nf; ++f) {
    const auto t = static_cast<std::size_t>(tile(f));
    const std::int32_t r = faces.find(static_cast<std::int32_t>(f));
    if (root[t] < 0) root[t] = r;
    else if (root[t] != r && !disconnected[t]) {
      disconnected[t] = 1;
      report("disconnected", "tile " + std::to_string(t) + " has faces " + std::to_string(root[t]) + " and " + std::to_string(f) +
                                 " with no path between them inside the tile", Vertex(), Face(f));
    }
  }
  for (std::size_t t = 0; t < nt; ++t)
    if (n_f[t] == 0) report("empty_tile", "tile " + std::to_string(t) + " has no face");

  // Edges per tile, and the edges between tiles grouped by tile pair.
  struct PairEdge {
    std::int32_t a, b;
    Edge e;
  };
  std::vector<PairEdge> pair_edges;
  for (std::size_t e = 0; e < mesh_.n_edges(); ++e) {
    const Halfedge h = mesh_.halfedge(Edge(e));
    const std::int32_t t1 = tile(mesh_.face(h).index());
    ++n_e[static_cast<std::size_t>(t1)];
    if (mesh_.is_boundary(h)) continue;
    const std::int32_t t2 = tile(mesh_.face(mesh_.opposite(h)).index());
    if (t2 != t1) {
      ++n_e[static_cast<std::size_t>(t2)];
      pair_edges.push_back({std::min(t1, t2), std::max(t1, t2), Edge(e)});
    }
  }

  // Around every vertex: the tiles there, each must be one fan; count tiles and tile vertices.
  std::vector<std::int32_t> n_tiles_at(mesh_.n_vertices(), 0);
  std::vector<char> is_tile_vertex(mesh_.n_vertices(), 0);
  std::vector<long> tile_vertices(nt, 0);
  std::vector<char> touches_boundary(nt, 0);
  std::vector<std::int32_t> ring;
  std::vector<std::int32_t> distinct;
  for (std::size_t vi = 0; vi < mesh_.n_vertices(); ++vi) {
    const Vertex v(vi);
    const bool on_boundary = mesh_.is_boundary(v);
    ring.clear();
    mesh_.for_each_outgoing(v, [&](Halfedge h) { ring.push_back(tile(mesh_.face(h).index())); });
    distinct = ring;
    std::sort(distinct.begin(), distinct.end());
    distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
    for (const std::int32_t t : distinct) {
      ++n_v[static_cast<std::size_t>(t)];
      if (on_boundary) touches_boundary[static_cast<std::size_t>(t)] = 1;
      // Fans: runs of t in the ring (cyclic unless on the boundary).
      int runs = 0;
      for (std::size_t i = 0; i < ring.size(); ++i) {
        const bool starts = ring[i] == t && (i == 0 ? (on_boundary || ring.back() != t) : ring[i - 1] != t);
        if (starts) ++runs;
      }
      if (runs == 0) runs = 1;  // the whole ring
      if (runs > 1)
        report("pinched_vertex", "tile " + std::to_string(t) + " meets " + vertex_text(v) + " in " + std::to_string(runs) + " fans", v);
    }
    n_tiles_at[vi] = static_cast<std::int32_t>(distinct.size());
    if (distinct.size() > 4)
      report("more_than_four", std::to_string(distinct.size()) + " tiles meet at " + vertex_text(v), v);
    if (distinct.size() >= 3 || (on_boundary && distinct.size() >= 2)) {
      is_tile_vertex[vi] = 1;
      for (const std::int32_t t : distinct) ++tile_vertices[static_cast<std::size_t>(t)];
    }
    // On the boundary only the tiles of the two boundary edges may be here (no lone-vertex contact).
    if (on_boundary)
      for (const std::int32_t t : distinct)
        if (t != ring.front() && t != ring.back())
          report("boundary_arcs", "tile " + std::to_string(t) + " touches the mesh boundary only at " + vertex_text(v), v);
  }

  // Euler characteristic and boundary loops per tile.
  std::vector<long> n_loops(nt, 0);
  std::vector<char> seen(mesh_.n_halfedges(), 0);
  auto tile_boundary = [&](Halfedge h) {
    return mesh_.is_boundary(h) || tile(mesh_.face(mesh_.opposite(h)).index()) != tile(mesh_.face(h).index());
  };
  for (std::size_t hs = 0; hs < mesh_.n_halfedges(); ++hs) {
    const Halfedge start(hs);
    if (seen[hs] || !tile_boundary(start)) continue;
    const std::int32_t t = tile(mesh_.face(start).index());
    ++n_loops[static_cast<std::size_t>(t)];
    Halfedge h = start;
    std::size_t steps = 0;
    do {
      seen[h.index()] = 1;
      Halfedge n = mesh_.next(h);
      while (!tile_boundary(n)) n = mesh_.next(mesh_.opposite(n));
      h = n;
    } while (h != start && ++steps <= mesh_.n_halfedges());
  }
  for (std::size_t t = 0; t < nt; ++t) {
    if (n_f[t] == 0) continue;
    const long chi = n_v[t] - n_e[t] + n_f[t];
    if (chi != 1)
      report("euler", "tile " + std::to_string(t) + " has V-E+F = " + std::to_string(n_v[t]) + "-" + std::to_string(n_e[t]) + "+" +
                          std::to_string(n_f[t]) + " = " + std::to_string(chi) + ", not 1", Vertex(), site_of(t));
    if (n_loops[t] != 1) report("boundary_loops", "tile " + std::to_string(t) + " has " + std::to_string(n_loops[t]) + " boundary loops", Vertex(), site_of(t));
    if (tile_vertices[t] < 3)
      report("few_tile_vertices", "tile " + std::to_string(t) + " has " + std::to_string(tile_vertices[t]) +
                                      " tile vertices (need 3 to be a corner of the rough layout)", Vertex(), site_of(t));
  }

  // Chains: the edges between each pair of tiles form exactly one path between two tile vertices.
  std::sort(pair_edges.begin(), pair_edges.end(),
            [](const PairEdge& x, const PairEdge& y) { return std::tie(x.a, x.b, x.e) < std::tie(y.a, y.b, y.e); });
  std::vector<std::int32_t> verts;
  for (std::size_t i = 0; i < pair_edges.size();) {
    std::size_t j = i;
    while (j < pair_edges.size() && pair_edges[j].a == pair_edges[i].a && pair_edges[j].b == pair_edges[i].b) ++j;
    const std::string pair = "tiles " + std::to_string(pair_edges[i].a) + " and " + std::to_string(pair_edges[i].b);
    verts.clear();
    for (std::size_t k = i; k < j; ++k) {
      const Halfedge h = mesh_.halfedge(pair_edges[k].e);
      verts.push_back(mesh_.from_vertex(h).value());
      verts.push_back(mesh_.to_vertex(h).value());
    }
    std::sort(verts.begin(), verts.end());
    verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
    auto local = [&](Vertex v) {
      return static_cast<std::int32_t>(std::lower_bound(verts.begin(), verts.end(), v.value()) - verts.begin());
    };
    UnionFind uf(verts.size());
    std::vector<std::int32_t> degree(verts.size(), 0);
    for (std::size_t k = i; k < j; ++k) {
      const Halfedge h = mesh_.halfedge(pair_edges[k].e);
      const std::int32_t a = local(mesh_.from_vertex(h)), b = local(mesh_.to_vertex(h));
      uf.unite(a, b);
      ++degree[static_cast<std::size_t>(a)];
      ++degree[static_cast<std::size_t>(b)];
    }
    std::size_t components = 0;
    for (std::size_t k = 0; k < verts.size(); ++k) components += uf.find(static_cast<std::int32_t>(k)) == static_cast<std::int32_t>(k);
    if (components > 1) report("shared_chains", pair + " share " + std::to_string(components) + " boundary chains", Vertex(verts.front()));
    bool ends = false, branches = false;
    for (std::size_t k = 0; k < verts.size(); ++k) {
      if (degree[k] > 2) branches = true;
      if (degree[k] == 1) {
        ends = true;
        if (!is_tile_vertex[static_cast<std::size_t>(verts[k])])
          report("chain_end", "the chain between " + pair + " ends at " + vertex_text(Vertex(verts[k])) +
                                  ", which is not a tile vertex", Vertex(verts[k]));
      }
    }
    if (branches) report("chain_branches", "the boundary between " + pair + " branches", Vertex(verts.front()));
    if (components == 1 && !ends && !branches) report("closed_chain", pair + " share a boundary chain that is a closed loop", Vertex(verts.front()));
    i = j;
  }

  // Mesh boundary: site on a boundary face; the tile's boundary edges form one arc.
  for (std::size_t t = 0; t < nt; ++t) {
    if (!touches_boundary[t] || !p_.corners[t].face.valid() || p_.corners[t].face.index() >= nf) continue;
    bool site_ok = false;
    for (const Vertex v : mesh_.vertices(p_.corners[t].face)) site_ok = site_ok || mesh_.is_boundary(v);
    if (!site_ok)
      report("boundary_site", "tile " + std::to_string(t) + " touches the mesh boundary but its site face " +
                                  std::to_string(p_.corners[t].face.value()) + " has no boundary vertex",
             Vertex(), site_of(t));
  }
  std::vector<long> arcs(nt, 0);
  for (const auto& loop : boundary_loops(mesh_)) {
    const std::size_t n = loop.size();
    for (std::size_t k = 0; k < n; ++k) {
      const std::int32_t t = tile(mesh_.face(loop[k]).index());
      const std::int32_t before = tile(mesh_.face(loop[(k + n - 1) % n]).index());
      if (t != before) ++arcs[static_cast<std::size_t>(t)];
    }
    // A loop that lies wholly in one tile is one arc of it.
    const std::int32_t t0 = tile(mesh_.face(loop[0]).index());
    if (std::all_of(loop.begin(), loop.end(), [&](Halfedge h) { return tile(mesh_.face(h).index()) == t0; }))
      ++arcs[static_cast<std::size_t>(t0)];
  }
  for (std::size_t t = 0; t < nt; ++t)
    if (arcs[t] > 1) report("boundary_arcs", "tile " + std::to_string(t) + " meets the mesh boundary in " + std::to_string(arcs[t]) + " arcs", Vertex(), site_of(t));
  return result_;
}

}  // namespace

TileValidation validate_tiles(const SurfaceMesh& mesh, const TilePartition& partition, std::size_t max_reported) {
  return Validator(mesh, partition, max_reported).run();
}

}  // namespace meshfit

#include "meshfit/segmentation/grow_tiles.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include "meshfit/core/assert.h"
#include "meshfit/core/error.h"
#include "meshfit/core/progress.h"
#include "meshfit/mesh/topology.h"
#include "meshfit/segmentation/creases.h"
#include "meshfit/segmentation/dual_graph.h"

namespace meshfit {

const char* corner_reason_name(CornerReason reason) {
  switch (reason) {
    case CornerReason::user: return "user";
    case CornerReason::seed: return "seed";
    case CornerReason::non_disk: return "non_disk";
    case CornerReason::boundary: return "boundary";
    case CornerReason::boundary_arcs: return "boundary_arcs";
    case CornerReason::shared_boundary: return "shared_boundary";
    case CornerReason::closed_chain: return "closed_chain";
    case CornerReason::more_than_four: return "more_than_four";
    case CornerReason::few_tile_vertices: return "few_tile_vertices";
    case CornerReason::crease: return "crease";
    case CornerReason::size: return "size";
  }
  return "unknown";
}

const char* disk_test_name(DiskTest test) { return test == DiskTest::exact ? "exact" : "paper"; }

const char* growth_bound_name(GrowthBound bound) {
  switch (bound) {
    case GrowthBound::no_free_face: return "no_free_face";
    case GrowthBound::rounds: return "rounds";
    case GrowthBound::corners: return "corners";
    case GrowthBound::invalid_tiles: return "invalid_tiles";
  }
  return "unknown";
}

namespace {

constexpr std::int32_t kMeshBoundary = -1;

//! Uniform integer in [0, n) from the generator's raw output (std::uniform_int_distribution is not
//! the same across standard libraries): reject the lowest 2^64 mod n values, then take the remainder.
std::uint64_t uniform_below(std::mt19937_64& rng, std::uint64_t n) {
  const std::uint64_t reject_below = (0 - n) % n;
  for (;;) {
    const std::uint64_t x = rng();
    if (x >= reject_below) return x % n;
  }
}

std::string vec_text(const Vec3& p) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

//! A corner the checks ask for, before it is added.
struct Candidate {
  CornerReason reason;
  std::int32_t face;
  std::int32_t blamed_tile;  // the tile that owns `face` (one new corner per tile and round)
  std::string where;         // for the error message when growth does not converge
  std::int32_t vertex = -1;  // the vertex where the condition fails, if there is one
  std::int32_t near = -1;    // when face < 0: a face of the place, for GrowthFailure
};

//! Lower value: added first when one tile is asked for several corners in one round.
int reason_priority(CornerReason r) {
  switch (r) {
    case CornerReason::non_disk: return 0;
    case CornerReason::boundary: return 1;
    case CornerReason::closed_chain: return 2;
    case CornerReason::shared_boundary: return 3;
    case CornerReason::boundary_arcs: return 4;
    case CornerReason::more_than_four: return 5;
    case CornerReason::few_tile_vertices: return 6;
    default: return 7;
  }
}

class TileGrower {
 public:
  TileGrower(const SurfaceMesh& mesh, const TileOptions& options)
      : mesh_(mesh),
        options_(options),
        graph_(build_dual_graph(mesh)),
        dijkstra_(graph_),
        nf_(mesh.n_faces()),
        tile_of_site_(nf_, -1),
        boundary_face_(nf_, 0),
        boundary_vertex_(mesh.n_vertices(), 0),
        near_boundary_(nf_, 0),
        face_stamp_(nf_, 0),
        vertex_stamp_(mesh.n_vertices(), 0),
        fan_count_(mesh.n_vertices(), 0),
        claim_dropped_(mesh.n_vertices(), 0),
        progress_(options.progress) {
    for (std::size_t v = 0; v < mesh.n_vertices(); ++v) boundary_vertex_[v] = mesh.is_boundary(Vertex(v)) ? 1 : 0;
    for (std::size_t f = 0; f < nf_; ++f)
      for (const Vertex v : mesh.vertices(Face(f)))
        if (boundary_vertex_[v.index()]) boundary_face_[f] = 1;
    // Faces off the boundary that share a vertex with a boundary face.
    std::vector<std::uint8_t> ring(mesh.n_vertices(), 0);
    for (std::size_t f = 0; f < nf_; ++f)
      if (boundary_face_[f])
        for (const Vertex v : mesh.vertices(Face(f))) ring[v.index()] = 1;
    for (std::size_t f = 0; f < nf_; ++f)
      if (!boundary_face_[f])
        for (const Vertex v : mesh.vertices(Face(f)))
          if (ring[v.index()]) near_boundary_[f] = 1;
    max_corners_ = options.max_corners ? options.max_corners : std::max<std::size_t>(64, nf_ / 8);
  }

  TilePartition run();

 private:
  std::int32_t tile_of(std::int32_t f) const { return tile_of_site_[static_cast<std::size_t>(dijkstra_.source(f))]; }
  double dist(std::int32_t f) const { return dijkstra_.distance(f); }
  //! (distance, face) order: "farther" wins.
  bool farther(std::int32_t a, std::int32_t b) const {
    return dist(a) != dist(b) ? dist(a) > dist(b) : a > b;
  }
  //! The tile on the other side of h, kMeshBoundary on the mesh boundary.
  std::int32_t label(Halfedge h) const {
    const Halfedge o = mesh_.opposite(h);
    return o.valid() ? tile_of(mesh_.face(o).value()) : kMeshBoundary;
  }
  bool is_site(std::int32_t f) const { return dijkstra_.source(f) == f; }
  std::int32_t boundary_site(const Candidate& c) const;
  //! The faces around boundary vertex v in order, from the one with the boundary edge leaving v to
  //! the one with the boundary edge entering it.
  void fan_of(Vertex v, std::vector<std::int32_t>& fan) const {
    fan.clear();
    mesh_.for_each_outgoing(v, [&](Halfedge h) { fan.push_back(mesh_.face(h).value()); });
  }

  void add_corners(const std::vector<Candidate>& found, int round);
  bool claim_fan(std::int32_t tile, Vertex v);
  void add_claims();
  void drop_claims(const std::vector<std::int32_t>& tiles);
  std::int32_t move_target(std::int32_t tile) const;
  void move_sites();
  bool apply_pending();
  void mark_changed(std::int32_t tile);
  bool replay(std::int32_t tile, Candidate& failure);
  void walk_loop(std::int32_t tile, std::vector<Halfedge>& loop) const;
  int tiles_around(Vertex v) const;
  void check_tiles(std::vector<Candidate>& found);
  std::string face_where(std::int32_t f) const {
    return "face " + std::to_string(f) + " at " + vec_text(mesh_.centroid(Face(f)));
  }
  std::string vertex_where(Vertex v) const {
    return "vertex " + std::to_string(v.value()) + " at " + vec_text(mesh_.position(v));
  }
  void add_size_corners(double radius, const ProgressSpan& progress);
  [[noreturn]] void fail(GrowthBound bound, const std::string& text, const std::vector<Candidate>& found) const;

  const SurfaceMesh& mesh_;
  const TileOptions& options_;
  DualGraph graph_;
  MultiSourceDijkstra dijkstra_;
  std::size_t nf_;
  std::size_t max_corners_ = 0;

  std::vector<std::int32_t> tile_of_site_;  // per face: the tile whose site it is, -1
  std::vector<Corner> corners_;
  std::vector<std::uint8_t> boundary_face_;    // per face: has a mesh-boundary vertex
  std::vector<std::uint8_t> boundary_vertex_;  // per vertex
  std::vector<std::uint8_t> near_boundary_;    // per face: off the boundary, sharing a vertex with a boundary face

  // Replay scratch: face_stamp_ == 2s queued in replay s, 2s+1 added; vertex_stamp_ == s: in the tile.
  std::vector<std::uint32_t> face_stamp_;
  std::vector<std::uint32_t> vertex_stamp_;
  std::vector<std::int32_t> fan_count_;  // per vertex, valid where vertex_stamp_ == stamp_
  std::uint32_t stamp_ = 0;
  std::vector<std::pair<double, std::int32_t>> heap_;
  std::vector<std::int32_t> order_;  // faces of the replayed tile in growth order

  // Per tile.
  std::vector<std::int32_t> loop_face_;  // a face on the tile's boundary, set by a successful replay
  std::vector<std::uint8_t> needs_replay_, needs_check_, in_check_set_;
  std::vector<std::int32_t> replay_list_, check_list_;
  std::vector<std::int32_t> changed_sources_;
  struct Claim {
    std::int32_t face, tile, vertex;
  };
  std::vector<Claim> claims_;                    // sources to add to existing tiles (claim_fan)
  std::vector<std::vector<Claim>> extra_sites_;  // per tile: its sites besides its corner's face
  std::vector<std::uint8_t> claim_dropped_;      // per vertex: a claim there was given up
  std::vector<std::int32_t> drops_;              // tiles to give up their claims (claim_fan)
  std::vector<std::pair<std::int32_t, std::int32_t>> moves_;  // (tile, face): its site moves there
  ProgressSpan progress_;  // see TileOptions::progress for the shares
};

void TileGrower::mark_changed(std::int32_t tile) {
  const auto t = static_cast<std::size_t>(tile);
  if (!needs_replay_[t]) {
    needs_replay_[t] = 1;
    replay_list_.push_back(tile);
  }
  if (!needs_check_[t]) {
    needs_check_[t] = 1;
    check_list_.push_back(tile);
  }
}

// Where a corner asked for near the mesh boundary goes. A tile meets the boundary in one arc of
// at least one edge, so around a boundary vertex only the tiles of its two faces with a boundary
// edge may have faces. A site on a face that touches the boundary at a vertex only makes a third
// tile there whenever those two faces are other tiles' (a lone boundary vertex), and a site one
// ring off the boundary grows a tile that reaches the boundary at once and asks for a boundary
// corner round after round until every face around that vertex is a site. Refining does not help:
// the vertex stays, with as many faces around it. So, but for the user's and the crease corners:
// - a corner on a face off the boundary that shares a vertex with a boundary face goes on the
//   boundary: the face with a boundary edge, not a site, at the boundary vertex nearest it;
// - a corner on a boundary face without a boundary edge goes on a face with one at its boundary
//   vertex, not a site, reached from it around that vertex (the fan between them) sooner than
//   its tile's site reaches it, so the new tile takes it (the paper's boundary rule: the new site
//   takes the face the tile reached), for the boundary rule's corners; the nearer one for others;
// else it stays where it was asked for.
std::int32_t TileGrower::boundary_site(const Candidate& c) const {
  if (c.reason == CornerReason::user || c.reason == CornerReason::crease || c.face < 0) return c.face;
  if (!options_.boundary_fans) return c.face;
  const std::int32_t f = c.face;
  const auto fu = static_cast<std::size_t>(f);
  if (!boundary_face_[fu] && !near_boundary_[fu]) return f;
  for (int i = 0; i < 3; ++i)
    if (mesh_.is_boundary(mesh_.halfedge(Face(f), i))) return f;
  const Vec3 centre = mesh_.centroid(Face(f));
  std::int32_t best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  std::vector<std::int32_t> fan;
  auto consider = [&](Vertex v) {
    fan_of(v, fan);
    if (fan.empty()) return;
    const auto at = std::find(fan.begin(), fan.end(), f);
    for (const std::size_t end : {std::size_t{0}, fan.size() - 1}) {
      const std::int32_t e = fan[end];
      if (is_site(e)) continue;
      double d = 0;
      if (at != fan.end()) {
        // Along the fan from e to f: an upper bound of e's distance to f.
        const auto k = static_cast<std::size_t>(at - fan.begin());
        for (std::size_t i = std::min(k, end); i < std::max(k, end); ++i)
          d += (mesh_.centroid(Face(fan[i])) - mesh_.centroid(Face(fan[i + 1]))).norm();
        if (c.reason == CornerReason::boundary && !(d < dist(f))) continue;
      } else {
        d = (mesh_.centroid(Face(e)) - centre).norm();
      }
      if (d < best_distance || (d == best_distance && e < best)) {
        best_distance = d;
        best = e;
      }
    }
  };
  if (boundary_face_[fu]) {
    for (const Vertex v : mesh_.vertices(Face(f)))
      if (boundary_vertex_[v.index()]) consider(v);
  } else {
    // The boundary vertex nearest f among those of the boundary faces around it.
    Vertex nearest;
    double nearest_distance = std::numeric_limits<double>::infinity();
    for (const Vertex u : mesh_.vertices(Face(f)))
      mesh_.for_each_outgoing(u, [&](Halfedge h) {
        for (const Vertex w : mesh_.vertices(mesh_.face(h))) {
          if (!boundary_vertex_[w.index()]) continue;
          const double d = (mesh_.position(w) - centre).squaredNorm();
          if (d < nearest_distance || (d == nearest_distance && w < nearest)) {
            nearest_distance = d;
            nearest = w;
          }
        }
      });
    if (nearest.valid()) consider(nearest);
  }
  return best >= 0 ? best : f;
}

void TileGrower::add_corners(const std::vector<Candidate>& asked, int round) {
  // Move corners near the boundary (boundary_site); one that would land on a face taken already
  // stays where it was asked for, and is dropped when that face is taken too (its tile grows
  // again and asks again).
  std::vector<Candidate> found;
  found.reserve(asked.size());
  {
    std::vector<std::int32_t> taken;
    for (const Candidate& c : asked) taken.push_back(c.face);
    std::sort(taken.begin(), taken.end());
    std::vector<std::int32_t> used;
    for (const Candidate& c : asked) {
      Candidate moved = c;
      moved.face = boundary_site(c);
      if (moved.face != c.face && std::binary_search(taken.begin(), taken.end(), moved.face)) moved.face = c.face;
      if (is_site(moved.face) || std::find(used.begin(), used.end(), moved.face) != used.end()) {
        if (c.blamed_tile >= 0) mark_changed(c.blamed_tile);
        continue;
      }
      used.push_back(moved.face);
      found.push_back(moved);
    }
  }
  std::vector<std::int32_t> faces;
  faces.reserve(found.size());
  for (const auto& c : found) {
    const auto id = static_cast<std::int32_t>(corners_.size());
    corners_.push_back({Face(c.face), c.reason, round,
                        Vertex(c.reason == CornerReason::crease || c.reason == CornerReason::user ? c.vertex : -1)});
    tile_of_site_[static_cast<std::size_t>(c.face)] = id;
    loop_face_.push_back(-1);
    extra_sites_.emplace_back();
    needs_replay_.push_back(0);
    needs_check_.push_back(0);
    in_check_set_.push_back(0);
    mark_changed(id);
    faces.push_back(c.face);
  }
  changed_sources_.clear();
  dijkstra_.add_sources(faces, changed_sources_);
  for (const std::int32_t s : changed_sources_) mark_changed(tile_of_site_[static_cast<std::size_t>(s)]);
}

// A tile that touches the mesh boundary at a lone vertex v (no boundary edge of it there) sits in
// v's fan between the tiles of v's two faces with a boundary edge. No new corner can fix that: a
// site on a face there without a boundary edge makes one more such tile, and the faces with the
// edges are often sites already. Instead its faces at v go to those two tiles (each the side of
// the fan nearer its own faces), as extra sites of theirs: a tile is the union of the Voronoi
// cells of its sites. False when that cannot be done (a face there is a site itself).
bool TileGrower::claim_fan(std::int32_t tile, Vertex v) {
  if (!options_.boundary_fans) return false;
  std::vector<std::int32_t> fan;
  fan_of(v, fan);
  if (fan.size() < 3 || claim_dropped_[v.index()]) return false;
  const std::int32_t a = tile_of(fan.front()), b = tile_of(fan.back());
  if (a == tile || b == tile) return false;
  // Faces of other tiles between a's faces and b's: each goes to the nearer end's tile, by count.
  std::size_t first = 0, last = fan.size() - 1;
  while (first + 1 < fan.size() && tile_of(fan[first + 1]) == a) ++first;
  while (last > 0 && tile_of(fan[last - 1]) == b) --last;
  if (first >= last) return false;
  std::vector<Claim> claims;
  for (std::size_t i = first + 1; i < last; ++i) {
    if (is_site(fan[i])) {
      // A site of the tile itself: its claims are given up, or its corner moves off the boundary
      // (move_target); then the tile is checked again. Another tile's: that tile's own check.
      if (tile_of(fan[i]) != tile) return false;
      if (fan[i] != corners_[static_cast<std::size_t>(tile)].face.value()) {
        drops_.push_back(tile);
        return true;
      }
      const std::int32_t to = move_target(tile);
      if (to < 0) return false;
      moves_.push_back({tile, to});
      return true;
    }
    claims.push_back({fan[i], i - first <= last - i ? a : b, v.value()});
  }
  claims_.insert(claims_.end(), claims.begin(), claims.end());
  return true;
}

void TileGrower::add_claims() {
  std::sort(claims_.begin(), claims_.end(), [](const Claim& x, const Claim& y) { return x.face < y.face; });
  claims_.erase(std::unique(claims_.begin(), claims_.end(), [](const Claim& x, const Claim& y) { return x.face == y.face; }),
                claims_.end());
  std::vector<std::int32_t> faces;
  for (const Claim& c : claims_) {
    tile_of_site_[static_cast<std::size_t>(c.face)] = c.tile;
    extra_sites_[static_cast<std::size_t>(c.tile)].push_back(c);
    mark_changed(c.tile);
    faces.push_back(c.face);
  }
  claims_.clear();
  changed_sources_.clear();
  dijkstra_.add_sources(faces, changed_sources_);
  for (const std::int32_t s : changed_sources_) mark_changed(tile_of_site_[static_cast<std::size_t>(s)]);
}

//! The face of the tile's corner's cell nearest it that is neither a boundary face nor shares a
//! vertex with one; -1 when there is none.
std::int32_t TileGrower::move_target(std::int32_t tile) const {
  const std::int32_t site = corners_[static_cast<std::size_t>(tile)].face.value();
  std::int32_t best = -1;
  std::vector<std::int32_t> cell{site};
  std::vector<std::uint8_t> seen(nf_, 0);  // cold path: a lone vertex at the tile's own corner
  seen[static_cast<std::size_t>(site)] = 1;
  for (std::size_t i = 0; i < cell.size(); ++i) {
    const auto fu = static_cast<std::size_t>(cell[i]);
    if (!boundary_face_[fu] && !near_boundary_[fu] && (best < 0 || farther(best, cell[i]))) best = cell[i];
    for (std::size_t k = 3 * fu; k < 3 * fu + 3; ++k) {
      const std::int32_t g = graph_.neighbors[k];
      if (g >= 0 && !seen[static_cast<std::size_t>(g)] && dijkstra_.source(g) == site) {
        seen[static_cast<std::size_t>(g)] = 1;
        cell.push_back(g);
      }
    }
  }
  return best;
}

void TileGrower::move_sites() {
  std::sort(moves_.begin(), moves_.end());
  moves_.erase(std::unique(moves_.begin(), moves_.end(), [](const auto& x, const auto& y) { return x.first == y.first; }), moves_.end());
  std::vector<std::int32_t> from, to;
  for (const auto& [tile, face] : moves_) {
    const std::int32_t site = corners_[static_cast<std::size_t>(tile)].face.value();
    from.push_back(site);
    to.push_back(face);
    tile_of_site_[static_cast<std::size_t>(site)] = -1;
    tile_of_site_[static_cast<std::size_t>(face)] = tile;
    corners_[static_cast<std::size_t>(tile)].face = Face(face);
    mark_changed(tile);
  }
  moves_.clear();
  changed_sources_.clear();
  dijkstra_.remove_sources(from, changed_sources_);
  dijkstra_.add_sources(to, changed_sources_);
  for (const std::int32_t s : changed_sources_)
    if (tile_of_site_[static_cast<std::size_t>(s)] >= 0) mark_changed(tile_of_site_[static_cast<std::size_t>(s)]);
}

//! Applies the drops, moves and claims claim_fan asked for; whether there were any.
bool TileGrower::apply_pending() {
  const bool any = !claims_.empty() || !drops_.empty() || !moves_.empty();
  if (!drops_.empty()) {
    std::sort(drops_.begin(), drops_.end());
    drops_.erase(std::unique(drops_.begin(), drops_.end()), drops_.end());
    drop_claims(drops_);
    drops_.clear();
  }
  if (!moves_.empty()) move_sites();
  if (!claims_.empty()) add_claims();
  return any;
}

// A tile that is no disk with its claimed faces gives them up, and their vertices are not claimed
// again (their tiles then ask for corners as without claims).
void TileGrower::drop_claims(const std::vector<std::int32_t>& tiles) {
  std::vector<std::int32_t> faces;
  for (const std::int32_t t : tiles) {
    for (const Claim& c : extra_sites_[static_cast<std::size_t>(t)]) {
      faces.push_back(c.face);
      tile_of_site_[static_cast<std::size_t>(c.face)] = -1;
      claim_dropped_[static_cast<std::size_t>(c.vertex)] = 1;
    }
    extra_sites_[static_cast<std::size_t>(t)].clear();
    mark_changed(t);
  }
  changed_sources_.clear();
  dijkstra_.remove_sources(faces, changed_sources_);
  for (const std::int32_t s : changed_sources_) mark_changed(tile_of_site_[static_cast<std::size_t>(s)]);
}

// Grows the tile again from its site over its own faces in (distance, face) order, as the paper's
// simultaneous growth adds them.
// Exact test: the tile is a Voronoi cell, so only its final shape matters. Growth often goes round
// a vertex from both sides and pinches it for a while before the fan closes; that is not a defect.
// So the replay tracks V−E+F and the number of pinched vertices face by face (O(1) each, see below) and,
// when the whole cell is not a disk, returns the face after which the tile never was a disk again.
// Paper test: the first face whose three vertices are already in the tile.
// Boundary rule (paper): the first boundary face reached when the site is not on the boundary.
bool TileGrower::replay(std::int32_t tile, Candidate& failure) {
  ++stamp_;
  MESHFIT_ENSURE(stamp_ < (1u << 31), "too many tile replays");
  const std::uint32_t queued = 2 * stamp_, added = 2 * stamp_ + 1;
  const std::int32_t site = corners_[static_cast<std::size_t>(tile)].face.value();
  const bool site_on_boundary = boundary_face_[static_cast<std::size_t>(site)] != 0;
  const bool paper = options_.disk_test == DiskTest::paper;
  const auto& nbr = graph_.neighbors;
  long n_v = 0, n_e = 0, n_f = 0, pinched = 0;
  std::int32_t broken_at = -1;  // face after which the tile has not been a disk since

  auto later = [](const std::pair<double, std::int32_t>& a, const std::pair<double, std::int32_t>& b) { return a > b; };
  heap_.clear();
  order_.clear();
  heap_.push_back({0.0, site});
  face_stamp_[static_cast<std::size_t>(site)] = queued;
  for (const Claim& c : extra_sites_[static_cast<std::size_t>(tile)]) {
    heap_.push_back({0.0, c.face});
    face_stamp_[static_cast<std::size_t>(c.face)] = queued;
  }
  std::make_heap(heap_.begin(), heap_.end(), later);
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), later);
    const std::int32_t f = heap_.back().second;
    heap_.pop_back();
    const auto fu = static_cast<std::size_t>(f);
    const auto vs = mesh_.vertices(Face(f));

    int shared_edges = 0, new_vertices = 0;
    for (std::size_t k = 3 * fu; k < 3 * fu + 3; ++k)
      if (nbr[k] >= 0 && face_stamp_[static_cast<std::size_t>(nbr[k])] == added) ++shared_edges;
    for (const Vertex v : vs)
      if (vertex_stamp_[v.index()] != stamp_) ++new_vertices;
    if (paper) {
      if (n_f > 0 && new_vertices == 0) {
        failure = {CornerReason::non_disk, f, tile, face_where(f)};
        return false;
      }
    } else {
      // Fans (runs of tile faces around a vertex) after adding f, from f's two neighbours at the
      // vertex: none in the tile starts a run, one extends it, two join two runs into one (or
      // close the last gap of a single run into the whole ring).
      for (std::size_t i = 0; i < 3; ++i) {
        const std::int32_t n1 = nbr[3 * fu + i], n2 = nbr[3 * fu + (i + 2) % 3];
        const bool in1 = n1 >= 0 && face_stamp_[static_cast<std::size_t>(n1)] == added;
        const bool in2 = n2 >= 0 && face_stamp_[static_cast<std::size_t>(n2)] == added;
        const auto vu = vs[i].index();
        const std::int32_t before = vertex_stamp_[vu] == stamp_ ? fan_count_[vu] : 0;
        const std::int32_t after = in1 && in2 ? std::max(1, before - 1) : in1 || in2 ? before : before + 1;
        pinched += (after > 1) - (before > 1);
        fan_count_[vu] = after;
      }
    }
    if (!site_on_boundary && boundary_face_[fu]) {
      failure = {CornerReason::boundary, f, tile, face_where(f)};
      return false;
    }

    face_stamp_[fu] = added;
    for (const Vertex v : vs) vertex_stamp_[v.index()] = stamp_;
    n_v += new_vertices;
    n_e += 3 - shared_edges;
    n_f += 1;
    order_.push_back(f);
    const bool disk = n_v - n_e + n_f == 1 && pinched == 0;
    if (disk) broken_at = -1;
    else if (broken_at < 0) broken_at = f;
    for (std::size_t k = 3 * fu; k < 3 * fu + 3; ++k) {
      const std::int32_t g = nbr[k];
      if (g < 0 || face_stamp_[static_cast<std::size_t>(g)] >= queued || tile_of(g) != tile) continue;
      face_stamp_[static_cast<std::size_t>(g)] = queued;
      heap_.push_back({dist(g), g});
      std::push_heap(heap_.begin(), heap_.end(), later);
    }
  }
  if (broken_at >= 0) {
    failure = {CornerReason::non_disk, broken_at, tile, face_where(broken_at)};
    return false;
  }
  // A face on the tile's boundary loop, to start walking it from: the latest added with a
  // neighbour outside the tile.
  for (auto it = order_.rbegin(); it != order_.rend(); ++it) {
    const auto fu = static_cast<std::size_t>(*it);
    bool outside = false;
    for (std::size_t k = 3 * fu; k < 3 * fu + 3; ++k) outside = outside || nbr[k] < 0 || face_stamp_[static_cast<std::size_t>(nbr[k])] != added;
    if (outside) {
      loop_face_[static_cast<std::size_t>(tile)] = *it;
      return true;
    }
  }
  MESHFIT_ENSURE(false, "disk tile " << tile << " has no boundary face");
}

// The boundary loop of a disk tile: halfedges inside the tile whose other side is another tile or
// the mesh boundary, in order along the loop.
void TileGrower::walk_loop(std::int32_t tile, std::vector<Halfedge>& loop) const {
  loop.clear();
  const std::int32_t f = loop_face_[static_cast<std::size_t>(tile)];
  MESHFIT_ENSURE(f >= 0, "tile " << tile << " has no boundary face");
  Halfedge start;
  for (int i = 0; i < 3 && !start.valid(); ++i)
    if (label(mesh_.halfedge(Face(f), i)) != tile) start = mesh_.halfedge(Face(f), i);
  MESHFIT_ENSURE(start.valid(), "face " << f << " is not on the boundary of tile " << tile);
  Halfedge h = start;
  const std::size_t limit = mesh_.n_halfedges() + 1;
  do {
    loop.push_back(h);
    Halfedge n = mesh_.next(h);
    for (;;) {
      const Halfedge o = mesh_.opposite(n);
      if (!o.valid() || tile_of(mesh_.face(o).value()) != tile) break;
      n = mesh_.next(o);
    }
    h = n;
    MESHFIT_ENSURE(loop.size() <= limit, "boundary loop of tile " << tile << " does not close");
  } while (h != start);
}

// Number of tiles around v (each tile is one fan there, so: the number of runs of equal tiles).
int TileGrower::tiles_around(Vertex v) const {
  int runs = 0;
  std::int32_t first = -2, prev = -2;
  mesh_.for_each_outgoing(v, [&](Halfedge h) {
    const std::int32_t t = tile_of(mesh_.face(h).value());
    if (first == -2) first = t;
    else if (t != prev) ++runs;
    prev = t;
  });
  if (boundary_vertex_[v.index()] || first != prev || runs == 0) ++runs;
  return runs;
}

void TileGrower::check_tiles(std::vector<Candidate>& found) {
  // The tiles to check: those changed since the last check and their neighbours (a tile's tile
  // vertices depend on the tiles around it).
  std::vector<std::int32_t> set;
  std::vector<Halfedge> loop;
  for (const std::int32_t t : check_list_) {
    in_check_set_[static_cast<std::size_t>(t)] = 1;
    set.push_back(t);
  }
  for (const std::int32_t t : check_list_) {
    walk_loop(t, loop);
    for (const Halfedge h : loop) {
      const std::int32_t u = label(h);
      if (u >= 0 && !in_check_set_[static_cast<std::size_t>(u)]) {
        in_check_set_[static_cast<std::size_t>(u)] = 1;
        set.push_back(u);
      }
    }
  }
  std::sort(set.begin(), set.end());

  struct Run {
    std::int32_t label;
    std::size_t start, length;  // in loop order, cyclic
  };
  std::vector<std::int32_t> labels;
  std::vector<Run> runs;
  std::vector<Vertex> crowded;
  for (const std::int32_t t : set) {
    const bool changed = needs_check_[static_cast<std::size_t>(t)] != 0;
    walk_loop(t, loop);
    const std::size_t n = loop.size();
    labels.resize(n);
    for (std::size_t i = 0; i < n; ++i) labels[i] = label(loop[i]);

    // Runs of equal labels around the cyclic loop; each run of another tile is one shared chain,
    // each run of kMeshBoundary one boundary arc, each label change a tile vertex.
    runs.clear();
    std::size_t begin = 0;
    while (begin < n && labels[begin] == labels[(begin + n - 1) % n]) ++begin;
    if (begin == n) {
      runs.push_back({labels[0], 0, n});
    } else {
      for (std::size_t i = 0; i < n;) {
        const std::size_t s = (begin + i) % n;
        std::size_t len = 1;
        while (len < n - i && labels[(s + len) % n] == labels[s]) ++len;
        runs.push_back({labels[s], s, len});
        i += len;
      }
    }
    const std::size_t tile_vertices = runs.size() == 1 ? 0 : runs.size();

    // Shared boundaries: per neighbour, count its runs; closed chain when one run is the whole loop.
    std::vector<Run> sorted = runs;
    std::stable_sort(sorted.begin(), sorted.end(), [](const Run& a, const Run& b) { return a.label < b.label; });
    for (std::size_t i = 0; i < sorted.size();) {
      std::size_t j = i;
      while (j < sorted.size() && sorted[j].label == sorted[i].label) ++j;
      const std::int32_t u = sorted[i].label;
      const bool own_pair = u >= 0 && (changed || needs_check_[static_cast<std::size_t>(u)]) &&
                            !(in_check_set_[static_cast<std::size_t>(u)] && u < t);
      if (own_pair && (j - i > 1 || tile_vertices == 0)) {
        // Site near the middle of the shortest chain, on the side farther from its site.
        std::size_t best = i;
        for (std::size_t k = i + 1; k < j; ++k)
          if (sorted[k].length < sorted[best].length) best = k;
        std::int32_t face = -1;
        const CornerReason reason = j - i > 1 ? CornerReason::shared_boundary : CornerReason::closed_chain;
        if (reason == CornerReason::shared_boundary) {
          const Halfedge h = loop[(sorted[best].start + sorted[best].length / 2) % n];
          const std::int32_t a = mesh_.face(h).value(), b = mesh_.face(mesh_.opposite(h)).value();
          face = farther(a, b) ? a : b;
          if (is_site(face)) face = face == a ? b : a;
        } else {
          for (const Halfedge h : loop)
            for (const std::int32_t c : {mesh_.face(h).value(), mesh_.face(mesh_.opposite(h)).value()})
              if (!is_site(c) && (face < 0 || farther(c, face))) face = c;
        }
        const Halfedge middle = loop[(sorted[best].start + sorted[best].length / 2) % n];
        const Vertex v = mesh_.from_vertex(middle);
        if (face >= 0 && !is_site(face)) {
          found.push_back({reason, face, tile_of(face),
                           "tiles " + std::to_string(t) + " and " + std::to_string(u) + " near " + vertex_where(v), v.value()});
        } else {
          found.push_back({reason, -1, t, "tiles " + std::to_string(t) + " and " + std::to_string(u) + " near " + vertex_where(v),
                           v.value(), mesh_.face(middle).value()});
        }
      }
      i = j;
    }

    // Mesh boundary: one arc of at least one edge, no lone boundary vertex on the loop.
    if (changed) {
      struct Contact {
        std::int32_t nearest = -1;  // the contact's tile face nearest a site: growth order
        std::int32_t free = -1;     // the nearest that is not a site (extra sites of a tile: claim_fan)
        Vertex lone;                // a lone boundary vertex's contact: the vertex (invalid for an arc)
        std::string where;
      };
      std::vector<Contact> contacts;
      auto consider = [&](Contact& c, std::int32_t f) {
        if (c.nearest < 0 || farther(c.nearest, f)) c.nearest = f;
        if (!is_site(f) && (c.free < 0 || farther(c.free, f))) c.free = f;
      };
      for (const Run& r : runs) {
        if (r.label != kMeshBoundary) continue;
        Contact c;
        for (std::size_t k = 0; k < r.length; ++k) consider(c, mesh_.face(loop[(r.start + k) % n]).value());
        c.where = "an arc near " + face_where(c.nearest);
        contacts.push_back(std::move(c));
      }
      for (std::size_t i = 0; i < n; ++i) {
        const Vertex v = mesh_.from_vertex(loop[i]);
        if (!boundary_vertex_[v.index()] || labels[i] == kMeshBoundary || labels[(i + n - 1) % n] == kMeshBoundary) continue;
        if (claim_fan(t, v)) continue;
        Contact c;
        mesh_.for_each_outgoing(v, [&](Halfedge h) {
          const std::int32_t f = mesh_.face(h).value();
          if (tile_of(f) == t) consider(c, f);
        });
        c.lone = v;
        c.where = "a lone boundary " + vertex_where(v);
        contacts.push_back(std::move(c));
      }
      std::sort(contacts.begin(), contacts.end(), [&](const Contact& a, const Contact& b) { return farther(b.nearest, a.nearest); });
      if (contacts.size() > 1) {
        // The second contact in growth order gets a site, as the paper's rule for the first one.
        // On its nearest face that is not a site (the tile's corner, or extra sites: claim_fan).
        const Contact& c = contacts[1];
        found.push_back({CornerReason::boundary_arcs, c.free, t, "tile " + std::to_string(t) + " at " + c.where, -1, c.nearest});
      } else if (contacts.size() == 1 && runs.size() >= 1 &&
                 std::none_of(runs.begin(), runs.end(), [](const Run& r) { return r.label == kMeshBoundary; })) {
        // Only a lone vertex: a site on a face there with a boundary edge.
        const Vertex v = contacts[0].lone;
        std::int32_t face = -1;
        mesh_.for_each_outgoing(v, [&](Halfedge h) {
          const std::int32_t c = mesh_.face(h).value();
          bool edge = false;
          for (int i = 0; i < 3; ++i) edge = edge || mesh_.is_boundary(mesh_.halfedge(Face(c), i));
          if (edge && !is_site(c) && (face < 0 || farther(c, face))) face = c;
        });
        found.push_back({CornerReason::boundary_arcs, face, face >= 0 ? tile_of(face) : t,
                         "tile " + std::to_string(t) + " at " + contacts[0].where, v.value(), contacts[0].nearest});
      }
    }

    // More than four tiles at a tile vertex.
    for (std::size_t i = 0; i < n; ++i)
      if (labels[i] != labels[(i + n - 1) % n]) {
        const Vertex v = mesh_.from_vertex(loop[i]);
        if (tiles_around(v) > 4) crowded.push_back(v);
      }

    // Fewer than three tile vertices: a site on the tile's boundary face farthest from its site
    // (near one of its tile vertices, so the new tile adds tile vertices instead of splitting chains).
    if (tile_vertices < 3) {
      std::int32_t face = -1;
      for (const Halfedge h : loop) {
        const std::int32_t c = mesh_.face(h).value();
        if (!is_site(c) && (face < 0 || farther(c, face))) face = c;
      }
      if (face < 0)
        for (const Halfedge h : loop)
          if (mesh_.opposite(h).valid()) {
            const std::int32_t c = mesh_.face(mesh_.opposite(h)).value();
            if (!is_site(c) && (face < 0 || farther(c, face))) face = c;
          }
      const std::int32_t site = corners_[static_cast<std::size_t>(t)].face.value();
      found.push_back({CornerReason::few_tile_vertices, face, face >= 0 ? tile_of(face) : t,
                       "tile " + std::to_string(t) + " (site " + face_where(site) + ") has " + std::to_string(tile_vertices) +
                           " tile vertices",
                       -1, site});
    }
  }

  std::sort(crowded.begin(), crowded.end());
  crowded.erase(std::unique(crowded.begin(), crowded.end()), crowded.end());
  for (const Vertex v : crowded) {
    // The face whose centroid is nearest the vertex, so the new tile takes the faces around it
    // (the farthest face can be a sliver whose centroid lies far from the vertex).
    std::int32_t face = -1;
    double best = std::numeric_limits<double>::infinity();
    mesh_.for_each_outgoing(v, [&](Halfedge h) {
      const std::int32_t c = mesh_.face(h).value();
      const double d = (mesh_.centroid(Face(c)) - mesh_.position(v)).squaredNorm();
      if (!is_site(c) && d < best) {
        best = d;
        face = c;
      }
    });
    found.push_back({CornerReason::more_than_four, face, face >= 0 ? tile_of(face) : -1,
                     std::to_string(tiles_around(v)) + " tiles at " + vertex_where(v), v.value(), mesh_.face(mesh_.vertex_halfedge(v)).value()});
  }

  for (const std::int32_t t : set) in_check_set_[static_cast<std::size_t>(t)] = 0;
  for (const std::int32_t t : check_list_) needs_check_[static_cast<std::size_t>(t)] = 0;
  check_list_.clear();
}

void TileGrower::fail(GrowthBound bound, const std::string& text, const std::vector<Candidate>& found) const {
  std::ostringstream s;
  s << "tile growth did not converge: " << text << " after " << corners_.size() << " corners; still failing:";
  std::array<int, n_corner_reasons> count{};
  for (const auto& c : found) ++count[static_cast<std::size_t>(c.reason)];
  for (int r = 0; r < n_corner_reasons; ++r) {
    if (!count[static_cast<std::size_t>(r)]) continue;
    const auto it = std::find_if(found.begin(), found.end(), [&](const Candidate& c) { return static_cast<int>(c.reason) == r; });
    s << " " << corner_reason_name(static_cast<CornerReason>(r)) << " (" << count[static_cast<std::size_t>(r)]
      << "x, first: " << it->where << ")";
  }
  std::vector<GrowthFailure> failures;
  failures.reserve(found.size());
  for (const auto& c : found) failures.push_back({c.reason, Face(c.face >= 0 ? c.face : c.near), Vertex(c.vertex)});
  throw TileGrowthError(s.str(), bound, std::move(failures));
}

// Farthest-point sampling: the face farthest from every site, (distance, face) the largest in
// lexicographic order, becomes the next site while it is farther than the radius. Distances only
// fall as sites are added, so a lazy max-heap of upper bounds finds it: of blocks of consecutive
// faces, each keyed by its largest (distance, face) when last scanned. The top block is scanned
// again; if it still beats the next key, its largest is the farthest face, else it goes back with
// its new key. (A heap of every face, as before, popped each of them at least once: 2.4M
// operations on a 38 MB heap at 1.2M faces; the same faces are picked.)
void TileGrower::add_size_corners(double radius, const ProgressSpan& progress) {
  using Key = std::pair<double, std::int32_t>;
  constexpr std::size_t block = 1024;
  const std::size_t n_blocks = (nf_ + block - 1) / block;
  auto scan = [&](std::size_t b) {
    Key best{-1.0, -1};
    for (std::size_t f = b * block; f < std::min(nf_, (b + 1) * block); ++f) best = std::max(best, Key{dist(static_cast<std::int32_t>(f)), static_cast<std::int32_t>(f)});
    return best;
  };
  std::vector<std::pair<Key, std::size_t>> heap;  // (key, block)
  heap.reserve(n_blocks);
  for (std::size_t b = 0; b < n_blocks; ++b)
    if (const Key k = scan(b); k.first > radius) heap.push_back({k, b});
  std::make_heap(heap.begin(), heap.end());
  std::size_t limit = max_corners_ / 2;
  if (options_.min_tile_faces > 0)
    limit = std::min(limit, static_cast<std::size_t>(static_cast<double>(nf_) / options_.min_tile_faces));
  std::vector<Candidate> one(1);
  double first = 0;  // the farthest distance before the first size corner
  while (!heap.empty() && corners_.size() < limit) {
    std::pop_heap(heap.begin(), heap.end());
    const std::size_t b = heap.back().second;
    heap.pop_back();
    const Key k = scan(b);
    if (!(k.first > radius)) continue;  // the whole block is near enough now
    if (!heap.empty() && k < heap.front().first) {  // another block may hold a farther face
      heap.push_back({k, b});
      std::push_heap(heap.begin(), heap.end());
      continue;
    }
    const auto [d, f] = k;
    // d is the farthest distance from every site, and only falls (see TileOptions::progress).
    if (first == 0) first = d;
    progress.report(std::log(first / d) / std::log(first / radius));
    one[0] = {CornerReason::size, f, -1, ""};
    add_corners(one, 0);
    heap.push_back({k, b});  // its key is an upper bound still
    std::push_heap(heap.begin(), heap.end());
  }
  progress.report(1.0);
}

TilePartition TileGrower::run() {
  progress_.report(0.0);
  // Initial sites: the user's faces, then one seeded pick in every component without one.
  std::vector<Candidate> initial;
  for (std::size_t i = 0; i < options_.corner_faces.size(); ++i) {
    const Face f = options_.corner_faces[i];
    if (!f.valid() || f.index() >= nf_)
      throw InvalidInputError("corner " + std::to_string(i) + " names face " + std::to_string(f.value()) + " of a mesh with " +
                              std::to_string(nf_) + " faces");
    for (std::size_t j = 0; j < i; ++j)
      if (options_.corner_faces[j] == f)
        throw InvalidInputError("corners " + std::to_string(j) + " and " + std::to_string(i) + " are both on " + face_where(f.value()));
    Vertex at;
    if (i < options_.corner_vertices.size()) {
      at = options_.corner_vertices[i];
      const auto vs = mesh_.vertices(f);
      if (at.valid() && std::find(vs.begin(), vs.end(), at) == vs.end())
        throw InvalidInputError("corner " + std::to_string(i) + ": vertex " + std::to_string(at.value()) + " is not a vertex of its face " +
                                std::to_string(f.value()));
    }
    initial.push_back({CornerReason::user, f.value(), -1, "", at.valid() ? at.value() : -1});
  }
  const double diagonal = mesh_.bounding_box().diagonal();
  if (options_.crease_angle != 0) {
    // Corners where creases meet or end and along them (after the user's, whose faces they keep off).
    const double spacing = options_.crease_spacing > 0     ? options_.crease_spacing * diagonal
                           : options_.max_tile_radius > 0 ? 2 * options_.max_tile_radius * diagonal
                                                          : std::numeric_limits<double>::max();
    const double separation = spacing < std::numeric_limits<double>::max() ? spacing / 4 : 0.05 * diagonal;
    std::size_t kept = 0;
    for (const CreaseCorner& c : crease_corners(mesh_, find_creases(mesh_, options_.crease_angle), spacing, separation))
      if (kept < max_corners_ / 2 &&
          std::find(options_.corner_faces.begin(), options_.corner_faces.end(), c.face) == options_.corner_faces.end()) {
        initial.push_back({CornerReason::crease, c.face.value(), -1, "", c.vertex.value()});
        ++kept;
      }
  }
  const FaceComponents comps = face_components(mesh_);
  std::vector<std::uint8_t> has_corner(comps.count, 0);
  for (const Candidate& c : initial) has_corner[static_cast<std::size_t>(comps.component[static_cast<std::size_t>(c.face)])] = 1;
  std::vector<std::size_t> offset(comps.count + 1, 0);
  for (std::size_t f = 0; f < nf_; ++f) ++offset[static_cast<std::size_t>(comps.component[f]) + 1];
  for (std::size_t c = 0; c < comps.count; ++c) offset[c + 1] += offset[c];
  std::vector<std::int32_t> by_component(nf_);
  {
    std::vector<std::size_t> fill(offset.begin(), offset.end() - 1);
    for (std::size_t f = 0; f < nf_; ++f) by_component[fill[static_cast<std::size_t>(comps.component[f])]++] = static_cast<std::int32_t>(f);
  }
  std::mt19937_64 rng(options_.seed);
  for (std::size_t c = 0; c < comps.count; ++c) {
    if (has_corner[c]) continue;
    const std::uint64_t pick = uniform_below(rng, offset[c + 1] - offset[c]);
    initial.push_back({CornerReason::seed, by_component[offset[c] + pick], -1, ""});
  }
  if (initial.size() > max_corners_) fail(GrowthBound::corners, "more than " + std::to_string(max_corners_) + " corners", initial);
  add_corners(initial, 0);
  const bool size_corners = options_.max_tile_radius > 0;
  progress_.report(0.3);
  if (size_corners) add_size_corners(options_.max_tile_radius * diagonal, progress_.sub(0.3, 0.85));
  ProgressSpan rounds = progress_.sub(size_corners ? 0.85 : 0.3, 1.0);

  std::vector<Candidate> found;
  for (int round = 1;; ++round) {
    // Phase 1: re-grow every changed tile; the first face that fails becomes a corner.
    const ProgressSpan this_round = rounds.sub(0.0, round == 1 ? 0.6 : 0.5);
    rounds = rounds.sub(round == 1 ? 0.6 : 0.5, 1.0);
    found.clear();
    std::sort(replay_list_.begin(), replay_list_.end());
    std::vector<std::int32_t> drop;
    for (std::size_t i = 0; i < replay_list_.size(); ++i) {
      const std::int32_t t = replay_list_[i];
      needs_replay_[static_cast<std::size_t>(t)] = 0;
      Candidate c;
      if (!replay(t, c)) {
        if (extra_sites_[static_cast<std::size_t>(t)].empty()) found.push_back(c);
        else drop.push_back(t);
      }
      this_round.report(static_cast<double>(i + 1) / static_cast<double>(replay_list_.size()));
    }
    replay_list_.clear();
    if (!drop.empty()) {
      drop_claims(drop);
      if (found.empty()) {
        if (round >= options_.max_rounds) fail(GrowthBound::rounds, std::to_string(options_.max_rounds) + " rounds", found);
        continue;
      }
    }
    // A failed tile grows again next round even when its new corner goes on another tile's face
    // (add_corners, boundary_site).
    for (const Candidate& c : found) mark_changed(c.blamed_tile);

    // Phase 2: when every tile is a disk, check how the tiles meet.
    if (found.empty()) {
      check_tiles(found);
      const bool claimed = apply_pending();
      if (found.empty() && claimed) {
        if (round >= options_.max_rounds) fail(GrowthBound::rounds, std::to_string(options_.max_rounds) + " rounds", found);
        continue;
      }
      if (found.empty()) {
        TilePartition p;
        p.tile_of_face.resize(nf_);
        for (std::size_t f = 0; f < nf_; ++f) p.tile_of_face[f] = TileId(tile_of(static_cast<std::int32_t>(f)));
        p.corners = corners_;
        p.rounds = round;
        progress_.report(1.0);
        return p;
      }
      // One new corner per tile and round, the most important reason first.
      std::stable_sort(found.begin(), found.end(), [](const Candidate& a, const Candidate& b) {
        if (reason_priority(a.reason) != reason_priority(b.reason)) return reason_priority(a.reason) < reason_priority(b.reason);
        return a.face < b.face;
      });
      // Every place that asks for a corner where all faces are sites already, so a caller can
      // refine them all at once.
      std::vector<Candidate> stuck;
      std::copy_if(found.begin(), found.end(), std::back_inserter(stuck), [](const Candidate& c) { return c.face < 0; });
      // With boundary_fans, a claim or a move elsewhere can free the place: fail only when no
      // candidate is left.
      if (!stuck.empty() && (!options_.boundary_fans || stuck.size() == found.size()))
        fail(GrowthBound::no_free_face, "no face left to put a corner on", stuck);
      std::vector<Candidate> kept;
      std::vector<std::uint8_t> blamed(corners_.size(), 0);
      for (const auto& c : found) {
        if (c.face < 0 || is_site(c.face)) {
          // Checked again next round, after the corners added elsewhere.
          if (options_.boundary_fans && c.blamed_tile >= 0) mark_changed(c.blamed_tile);
          continue;
        }
        if (blamed[static_cast<std::size_t>(c.blamed_tile)]) continue;
        blamed[static_cast<std::size_t>(c.blamed_tile)] = 1;
        // Two reasons may pick the same face in different tiles' checks: add it once.
        if (std::any_of(kept.begin(), kept.end(), [&](const Candidate& k) { return k.face == c.face; })) continue;
        kept.push_back(c);
      }
      found.swap(kept);
    }
    if (round >= options_.max_rounds) fail(GrowthBound::rounds, std::to_string(options_.max_rounds) + " rounds", found);
    if (corners_.size() + found.size() > max_corners_) fail(GrowthBound::corners, "more than " + std::to_string(max_corners_) + " corners", found);
    add_corners(found, round);
  }
}

}  // namespace

TilePartition grow_tiles(const SurfaceMesh& mesh, const TileOptions& options) {
  if (mesh.empty()) throw InvalidInputError("cannot grow tiles on an empty mesh");
  if (!(options.max_tile_radius >= 0) || !std::isfinite(options.max_tile_radius))
    throw InvalidInputError("the largest tile radius must be a non-negative fraction of the diagonal, not " + std::to_string(options.max_tile_radius));
  if (!(options.min_tile_faces >= 0) || !std::isfinite(options.min_tile_faces))
    throw InvalidInputError("the smallest number of faces per tile must be non-negative, not " + std::to_string(options.min_tile_faces));
  if (!(options.crease_spacing >= 0) || !std::isfinite(options.crease_spacing))
    throw InvalidInputError("the crease corner spacing must be a non-negative fraction of the diagonal, not " + std::to_string(options.crease_spacing));
  TileGrower grower(mesh, options);
  return grower.run();
}

}  // namespace meshfit

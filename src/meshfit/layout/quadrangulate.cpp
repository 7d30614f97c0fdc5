#include "meshfit/layout/quadrangulate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <tuple>

#include "meshfit/layout/detail/matching.h"
#include "meshfit/layout/detail/patch_surgery.h"
#include "meshfit/layout/merge_patches.h"
#include "meshfit/layout/refine_layout.h"
#include "meshfit/layout/cut_mesh.h"
#include "meshfit/segmentation/creases.h"

namespace meshfit {
namespace {

constexpr double pi = 3.14159265358979323846;

// The unit direction a side leaves its corner in: towards its point at 20% of its arc length.
Vec3 leaving(const SurfaceMesh& m, const std::vector<SurfacePoint>& path, bool from_start) {
  const double target = 0.2 * path_length(m, path);
  const std::size_t n = path.size();
  auto at = [&](std::size_t i) { return path[from_start ? i : n - 1 - i].position(m); };
  const Vec3 origin = at(0);
  double acc = 0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double step = (at(i + 1) - at(i)).norm();
    if (acc + step >= target && step > 0) {
      const Vec3 p = at(i) + (target - acc) / step * (at(i + 1) - at(i));
      const Vec3 d = p - origin;
      return d.norm() > 0 ? Vec3(d.normalized()) : Vec3::Zero();
    }
    acc += step;
  }
  const Vec3 d = at(n - 1) - origin;
  return d.norm() > 0 ? Vec3(d.normalized()) : Vec3::Zero();
}

double angle(const Vec3& a, const Vec3& b) { return std::acos(std::clamp(a.dot(b), -1.0, 1.0)); }

// Per side of p: its arc length, and the angle at its start corner (between it and the previous side).
struct Shape {
  std::vector<double> lengths, angles;  // radians
};

Shape shape_of(const PatchLayout& l, const Patch& p) {
  const SurfaceMesh& m = l.base();
  Shape s;
  const std::size_t n = p.sides.size();
  for (std::size_t i = 0; i < n; ++i) {
    const PatchSide& side = p.sides[i];
    const PatchSide& prev = p.sides[(i + n - 1) % n];
    s.lengths.push_back(path_length(m, l.curve(side.curve).path));
    const Vec3 out = leaving(m, l.curve(side.curve).path, side.forward);
    const Vec3 back = leaving(m, l.curve(prev.curve).path, !prev.forward);
    s.angles.push_back(angle(out, back));
  }
  return s;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// --- (a) pairing triangles

struct Candidate {
  bool preferred;  // across a curve QuadrangulateOptions::prefer_merge_across accepts: matched first
  double score;
  PatchId a, b;
  CurveId across;  // the curve between them
};

// How far from a good quad the merge of triangles a and b (sharing curve k) would be: the corner
// angles' distance from 90 degrees (radians) plus the log of the side-length ratio.
double merge_score(const PatchLayout& l, PatchId a, PatchId b, CurveId k) {
  std::vector<double> angles, lengths;
  for (PatchId p : {a, b}) {
    const Patch& patch = l.patch(p);
    const Shape s = shape_of(l, patch);
    const std::size_t i = patch.side_along(k);
    // Corners: start of k (i), end of k (i + 1), the one opposite k (i + 2).
    angles.push_back(s.angles[(i + 2) % 3]);
    angles.push_back(s.angles[i]);
    angles.push_back(s.angles[(i + 1) % 3]);
    lengths.push_back(s.lengths[(i + 1) % 3]);
    lengths.push_back(s.lengths[(i + 2) % 3]);
  }
  // The shared curve's ends: a's start of k is b's end of k, so the quad's angles there add up.
  const double quad[4] = {angles[0], angles[3], angles[1] + angles[5], angles[2] + angles[4]};
  double score = 0;
  for (double x : quad) score += std::abs(x - pi / 2);
  const double lo = *std::min_element(lengths.begin(), lengths.end()), hi = *std::max_element(lengths.begin(), lengths.end());
  return score + (lo > 0 ? std::log(hi / lo) : 10.0);
}

// Per corner, the live patches around it (a patch counted once per time it passes the corner),
// and whether a curve on the mesh boundary ends there.
struct CornerPatches {
  std::vector<std::int32_t> patches;
  std::vector<char> on_boundary;
};

CornerPatches corner_patches(const PatchLayout& l) {
  CornerPatches r{std::vector<std::int32_t>(l.corners().size(), 0), std::vector<char>(l.corners().size(), 0)};
  for (const Patch& p : l.patches())
    if (p.alive)
      for (const PatchSide& s : p.sides) ++r.patches[l.side_start(s).index()];
  for (const Curve& c : l.curves())
    if (c.alive && c.on_mesh_boundary()) r.on_boundary[c.start.index()] = r.on_boundary[c.end.index()] = 1;
  return r;
}

// How many merges each corner can take: a merge across a curve takes one patch from each of its
// ends, and a corner off the mesh boundary left in two patches is a doublet (see doublet_corners),
// so with `options.keep_corners_in_three` such a corner takes at most its patch count minus three.
// Corners on the mesh boundary, and every corner without that option, take any number.
std::vector<std::int32_t> merge_capacity(const PatchLayout& l, const QuadrangulateOptions& options) {
  constexpr std::int32_t unlimited = std::numeric_limits<std::int32_t>::max();
  const CornerPatches around = corner_patches(l);
  std::vector<std::int32_t> capacity(l.corners().size(), unlimited);
  if (options.keep_corners_in_three)
    for (std::size_t c = 0; c < capacity.size(); ++c)
      if (!around.on_boundary[c]) capacity[c] = std::max(0, around.patches[c] - 3);
  return capacity;
}

// A maximum matching of adjacent triangles: preferred then best-shaped pairs first, enlarged by
// augmenting paths that leave the preferred pairs as they are; then, worst-shaped first, the pairs
// that would leave a corner in two patches are given up (their triangles are walked or split).
std::vector<std::pair<PatchId, PatchId>> match_triangles(const PatchLayout& l, const QuadrangulateOptions& options) {
  const std::vector<std::int32_t> capacity = merge_capacity(l, options);
  auto ends = [&](CurveId k) { return std::array<std::size_t, 2>{l.curve(k).start.index(), l.curve(k).end.index()}; };
  std::vector<Candidate> candidates;
  std::vector<std::vector<std::int32_t>> adjacent(l.patches().size());
  for (std::size_t ps = 0; ps < l.patches().size(); ++ps) {
    const Patch& p = l.patches()[ps];
    if (!p.alive || !p.is_triangle()) continue;
    for (const PatchSide& s : p.sides) {
      const Curve& c = l.curve(s.curve);
      const PatchId other = s.forward ? c.right : c.left;
      if (!other.valid() || other.index() <= ps || !l.patch(other).alive || !l.patch(other).is_triangle()) continue;
      if (detail::shared_curves(l, PatchId(ps), other).size() != 1) continue;
      if (capacity[c.start.index()] == 0 || capacity[c.end.index()] == 0) continue;
      const bool preferred = options.prefer_merge_across && options.prefer_merge_across(l, s.curve);
      candidates.push_back({preferred, merge_score(l, PatchId(ps), other, s.curve), PatchId(ps), other, s.curve});
      adjacent[ps].push_back(other.value());
      adjacent[other.index()].push_back(static_cast<std::int32_t>(ps));
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    return x.preferred != y.preferred ? x.preferred : x.score < y.score;
  });
  std::vector<std::int32_t> mate(l.patches().size(), -1);
  std::vector<char> locked(l.patches().size(), 0);  // matched as preferred: augmenting paths leave them
  std::vector<std::int32_t> used(l.corners().size(), 0);
  for (const Candidate& c : candidates) {
    const auto e = ends(c.across);
    if (mate[c.a.index()] < 0 && mate[c.b.index()] < 0 && used[e[0]] < capacity[e[0]] && used[e[1]] < capacity[e[1]]) {
      mate[c.a.index()] = c.b.value();
      mate[c.b.index()] = c.a.value();
      locked[c.a.index()] = locked[c.b.index()] = c.preferred;
      ++used[e[0]], ++used[e[1]];
    }
  }
  // Then to a maximum matching by augmenting paths, through odd cycles of triangles too (a
  // triangle left over costs a strip of splits through the quads beyond it).
  detail::maximum_matching(adjacent, mate, locked);
  std::fill(used.begin(), used.end(), 0);
  std::vector<const Candidate*> matched;
  for (const Candidate& c : candidates)
    if (mate[c.a.index()] == c.b.value()) {
      matched.push_back(&c);
      for (std::size_t e : ends(c.across)) ++used[e];
    }
  for (auto it = matched.rbegin(); it != matched.rend(); ++it) {
    const auto e = ends((*it)->across);
    if (used[e[0]] <= capacity[e[0]] && used[e[1]] <= capacity[e[1]]) continue;
    mate[(*it)->a.index()] = mate[(*it)->b.index()] = -1;
    --used[e[0]], --used[e[1]];
  }
  std::vector<std::pair<PatchId, PatchId>> pairs;
  for (std::size_t p = 0; p < mate.size(); ++p)
    if (mate[p] > static_cast<std::int32_t>(p)) pairs.emplace_back(PatchId(p), PatchId(mate[p]));
  return pairs;
}

// --- (b) strips

// The curves to split: every side of a left-over triangle, carried to the opposite side of each quad.
std::vector<char> curves_to_split(const PatchLayout& l) {
  std::vector<char> split(l.curves().size(), 0);
  std::deque<CurveId> queue;
  auto mark = [&](CurveId k) {
    if (split[k.index()]) return;
    split[k.index()] = 1;
    queue.push_back(k);
  };
  for (const Patch& p : l.patches())
    if (p.alive && p.is_triangle())
      for (const PatchSide& s : p.sides) mark(s.curve);
  while (!queue.empty()) {
    const CurveId k = queue.front();
    queue.pop_front();
    const Curve& c = l.curve(k);
    for (PatchId p : {c.left, c.right}) {
      if (!p.valid() || !l.patch(p).is_quad()) continue;
      mark(l.patch(p).sides[(l.patch(p).side_along(k) + 2) % 4].curve);
    }
  }
  return split;
}

// The index of the point of k's snapped path nearest its arc-length middle, inserting the middle of
// the edge when the path is one segment along an edge. The path is replaced by its snapped form.
std::size_t middle_point(PatchLayout& l, CurveId k) {
  const SurfaceMesh& m = l.base();
  const Curve& c = l.curve(k);
  std::vector<SurfacePoint> path = snap_path(m, c.path, CutOptions{}.snap_fraction);
  if (path.size() < 2) throw TopologyError("curve " + std::to_string(k.value()) + " collapses when the mesh is cut");
  path.front() = c.path.front();
  path.back() = c.path.back();
  if (path.size() == 2) {
    // One segment: along an edge it gets that edge's middle; across a face there is no point for a corner.
    const SurfacePoint &a = path[0], &b = path[1];
    Halfedge h;
    double ta = 0, tb = 0;
    auto on = [&](const SurfacePoint& x, Halfedge e, double& t) {
      if (x.is_vertex()) {
        t = x.vertex == m.from_vertex(e) ? 0 : 1;
        return x.vertex == m.from_vertex(e) || x.vertex == m.to_vertex(e);
      }
      t = x.halfedge == e ? x.t : 1 - x.t;
      return m.edge(x.halfedge) == m.edge(e);
    };
    std::vector<Face> faces;
    faces_containing(m, a, faces);
    for (Face f : faces)
      for (int i = 0; i < 3 && !h.valid(); ++i)
        if (on(a, m.halfedge(f, i), ta) && on(b, m.halfedge(f, i), tb)) h = m.halfedge(f, i);
    if (!h.valid())
      throw TopologyError("curve " + std::to_string(k.value()) + " crosses a single mesh face: it has no point inside for a new corner");
    path.insert(path.begin() + 1, SurfacePoint::on_edge(h, 0.5 * (ta + tb)));
  }
  const double half = 0.5 * path_length(m, path);
  double acc = 0, best_d = std::numeric_limits<double>::infinity();
  std::size_t best = 1;
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    acc += (path[i].position(m) - path[i - 1].position(m)).norm();
    if (std::abs(acc - half) < best_d) {
      best_d = std::abs(acc - half);
      best = i;
    }
  }
  l.set_path(k, std::move(path));
  return best;
}

struct Crossing {  // a quad crossed once: a curve from corner a to corner b
  PatchId patch;
  CornerId a, b;
  std::vector<SurfacePoint> path;
};
struct Star {  // a triangle, or a quad crossed twice: spokes from a centre corner
  PatchId patch;
  SurfacePoint centre;
  std::vector<CornerId> ms;
  std::vector<std::vector<SurfacePoint>> paths;
};

std::string patch_name(PatchId p) { return "patch " + std::to_string(p.value()); }

//! A new curve's route inside patch p between boundary points xa and xb (cut vertices va, vb):
//! large patches are searched first (A* along edges, near-linear); the Tutte embedding, which cannot
//! fail but costs a sparse solve over the patch, is the fallback and the way for small ones. The
//! route is replaced by its plane curve (§2.3) when options.smooth and that is valid.
struct Chord {
  std::vector<SurfacePoint> path;  //!< empty when there is no route
  bool disk = true;                //!< false: p was to be embedded and is not a disk
};
Chord route_chord(detail::PatchRouter& router, PatchId p, Vertex va, Vertex vb, const SurfacePoint& xa, const SurfacePoint& xb,
                  const QuadrangulateOptions& options, QuadrangulateReport& report) {
  Chord chord;
  router.select(p);
  if (router.n_faces(p) > options.max_embedded_faces) chord.path = router.search(va, vb, xa, xb);
  if (chord.path.empty()) {
    if (!router.embed(p)) {
      chord.disk = false;
      return chord;
    }
    ++report.embedded_patches;
    chord.path = router.route(va, SurfacePoint::at_vertex(vb), xa, xb);
    if (chord.path.empty()) return chord;
  }
  if (options.smooth)
    if (std::vector<SurfacePoint> smooth = router.smoothed(va, vb, chord.path, options.max_length_ratio); !smooth.empty()) {
      chord.path = std::move(smooth);
      ++report.smoothed;
    }
  return chord;
}

// --- (a') walking left-over triangles to each other through quads

//! The index in p's side list of the (only) curve p shares with q.
std::size_t side_towards(const PatchLayout& l, PatchId p, PatchId q) { return l.patch(p).side_along(detail::shared_curves(l, p, q).front()); }

//! Joins left-over triangles in pairs through the quads between them, and walks each one still
//! alone to the mesh boundary, where the side it reaches is split at its middle (a corner there
//! makes it a quad; no patch is across). QuadrangulateOptions::walk_triangles. The walks are found
//! first, by breadth-first search over patches sharing one curve, from each left-over triangle in
//! id order through quads no earlier walk uses: pairs first (to the nearest other left-over
//! triangle), then the boundary (the nearest patch with a boundary side, its longest); all
//! diagonals are routed in one cut, then split and merged in order. `changed` is set once the
//! layout is about to be changed (before the first split).
void walk_left_over_triangles(PatchLayout& l, const QuadrangulateOptions& options, QuadrangulateReport& report, bool& changed) {
  const SurfaceMesh& m = l.base();
  const std::size_t np = l.patches().size();
  std::vector<char> left_over(np, 0), used(np, 0);
  std::size_t n_left = 0;
  for (std::size_t p = 0; p < np; ++p)
    if (l.patches()[p].alive && l.patches()[p].is_triangle()) left_over[p] = 1, ++n_left;
  if (n_left == 0) return;
  // 1. The walks.
  struct Walk {
    std::vector<PatchId> patches;  //!< the walking triangle, then the quads on the way
    PatchId partner;               //!< the triangle it merges with at the end; or
    CurveId boundary;              //!< the last patch's side on the mesh boundary, split at its middle
    bool strict = true;            //!< keeps every corner in three patches or more
  };
  std::vector<Walk> walks;
  std::vector<std::int32_t> from(np, -1), seen(np, -1);
  // Whether a walk may pass quad x from its side towards `from[x]` out through side `exit` (and,
  // with `merge`, merge there): the corners that lose a patch on the way have one to spare (see
  // step 2; the walk as a whole is checked there).
  const std::vector<std::int32_t> capacity = merge_capacity(l, options);
  auto can_pass = [&](PatchId x, std::size_t exit, bool merge) {
    const auto& sides = l.patch(x).sides;
    const std::size_t entry = side_towards(l, x, PatchId(from[x.index()]));
    const std::size_t turn = (exit + 4 - entry) % 4;
    auto spare = [&](std::size_t j) { return capacity[l.side_start(sides[(entry + j) % 4]).index()] >= 1; };
    const bool step = turn == 1 ? spare(0) : turn == 3 ? spare(1) : spare(0) || spare(1);
    return step && (!merge || (spare(turn) && spare((turn + 1) % 4)));
  };
  auto search = [&](std::size_t t, bool to_boundary, bool strict) -> std::optional<Walk> {
    const auto stamp = static_cast<std::int32_t>((strict ? 0 : 2 * np) + (to_boundary ? np + t : t));
    auto path_to = [&](PatchId last) {
      std::vector<PatchId> path;
      for (PatchId q = last; q.index() != t; q = PatchId(from[q.index()])) path.push_back(q);
      path.push_back(PatchId(t));
      std::reverse(path.begin(), path.end());
      return path;
    };
    std::deque<PatchId> queue = {PatchId(t)};
    seen[t] = stamp;
    while (!queue.empty()) {
      const PatchId x = queue.front();
      queue.pop_front();
      if (to_boundary) {
        CurveId longest;
        double length = -1;
        for (const PatchSide& s : l.patch(x).sides) {
          const Curve& c = l.curve(s.curve);
          if ((s.forward ? c.right : c.left).valid()) continue;
          if (const double d = path_length(m, c.path); d > length) longest = s.curve, length = d;
        }
        if (longest.valid() && (!strict || x.index() == t || can_pass(x, l.patch(x).side_along(longest), false)))
          return Walk{path_to(x), PatchId(), longest, strict};
      }
      for (const PatchSide& s : l.patch(x).sides) {
        const Curve& c = l.curve(s.curve);
        const PatchId y = s.forward ? c.right : c.left;
        if (!y.valid() || !l.patch(y).alive || seen[y.index()] == stamp || used[y.index()]) continue;
        if (detail::shared_curves(l, x, y).size() != 1) continue;
        const bool passes = !strict || x.index() == t || can_pass(x, l.patch(x).side_along(s.curve), left_over[y.index()] != 0);
        if (left_over[y.index()]) {
          // Adjacent to t: the matching would have paired them (or not, to keep a corner from two patches).
          if (to_boundary || x.index() == t || !passes) continue;
          return Walk{path_to(x), y, CurveId(), strict};
        }
        if (!l.patch(y).is_quad() || !passes) continue;
        seen[y.index()] = stamp;
        from[y.index()] = x.value();
        queue.push_back(y);
      }
    }
    return std::nullopt;
  };
  // Walks that keep every corner in three patches first; where there is none, the nearest walk
  // (a corner left in two patches costs less than the strips of splits of a triangle left over).
  for (const bool strict : {true, false})
  for (const bool to_boundary : {false, true})
    for (std::size_t t = 0; t < np; ++t) {
      if (!left_over[t] || used[t]) continue;
      std::optional<Walk> walk = search(t, to_boundary, strict);
      if (!walk) continue;
      for (PatchId q : walk->patches) used[q.index()] = 1;
      if (walk->partner.valid()) used[walk->partner.index()] = 1;
      walks.push_back(std::move(*walk));
    }
  if (walks.empty()) return;
  // 2. Each quad's diagonal: the triangle split off beside the walking one holds the entry side,
  // the other the exit side (and one more); across the quad, the shorter diagonal unless the other
  // one keeps a corner from two patches. A step takes a patch from the entry side's end off the
  // diagonal and gives one to the far end of the diagonal; the last merge takes one from both ends
  // of the exit side. A walk found as keeping every corner in three patches (see merge_capacity)
  // that would not as a whole is not taken; its triangles are split.
  std::vector<std::int32_t> spare = capacity;
  struct Step {
    PatchId quad;
    CornerId a, b;  //!< split_patch_along(quad, a, b): the quad keeps the exit's piece
    std::vector<SurfacePoint> path;
  };
  const CutLayout cut = l.cut();
  detail::PatchRouter router(l, cut);
  std::vector<std::pair<Walk, std::vector<Step>>> planned;
  for (Walk& walk : walks) {
    const std::vector<PatchId>& path = walk.patches;
    std::vector<Step> steps;
    std::vector<std::int32_t> after = spare;
    auto take = [&](CornerId c) { return --after[c.index()] >= 0; };
    bool room = true;
    for (std::size_t i = 1; i < path.size() && room; ++i) {
      const PatchId q = path[i];
      const auto& sides = l.patch(q).sides;
      const std::size_t entry = side_towards(l, q, path[i - 1]);
      const std::size_t exit = i + 1 < path.size()       ? side_towards(l, q, path[i + 1])
                               : walk.partner.valid() ? side_towards(l, q, walk.partner)
                                                      : l.patch(q).side_along(walk.boundary);
      auto corner = [&](std::size_t j) { return l.side_start(sides[(entry + j) % 4]); };
      auto at = [&](CornerId c) { return l.corner(c).point.position(m); };
      const std::size_t turn = (exit + 4 - entry) % 4;
      bool through_1_3 = turn == 1 || (turn == 2 && (at(corner(1)) - at(corner(3))).norm() <= (at(corner(0)) - at(corner(2))).norm());
      // Through 1-3 the entry side's end 0 loses a patch, through 0-2 its end 1.
      if (turn == 2 && after[(through_1_3 ? corner(0) : corner(1)).index()] < 1) through_1_3 = !through_1_3;
      const CornerId a = through_1_3 ? corner(1) : corner(2), b = through_1_3 ? corner(3) : corner(0);
      if (after[b.index()] < std::numeric_limits<std::int32_t>::max()) ++after[b.index()];
      if (!take(through_1_3 ? corner(0) : corner(1))) room = !walk.strict;
      if (i + 1 == path.size() && walk.partner.valid() && !(take(corner(turn)) && take(corner((turn + 1) % 4))))
        room = !walk.strict;
      if (!room) break;
      const SurfacePoint &xa = l.corner(a).point, &xb = l.corner(b).point;
      Chord chord = route_chord(router, q, router.cut_vertex(xa), router.cut_vertex(xb), xa, xb, options, report);
      if (chord.path.empty()) break;
      steps.push_back({q, a, b, std::move(chord.path)});
    }
    if (room && steps.size() + 1 == path.size()) {
      spare = std::move(after);
      planned.emplace_back(std::move(walk), std::move(steps));
    }
  }
  // 3. Split and merge along each walk; at its end, the merge with the partner or the boundary
  // side's middle corner.
  changed = !planned.empty();
  for (auto& [walk, steps] : planned) {
    PatchId walking = walk.patches.front();
    for (Step& step : steps) {
      const PatchId beside = detail::split_patch_along(l, step.quad, step.a, step.b, std::move(step.path)).first;
      detail::merge_triangles_unchecked(l, walking, beside);
      walking = step.quad;
    }
    if (walk.partner.valid()) {
      detail::merge_triangles_unchecked(l, walking, walk.partner);
      report.triangles_walked += 2;
    } else {
      l.split_curve(walk.boundary, middle_point(l, walk.boundary));
      ++report.triangles_to_boundary;
    }
    report.quads_walked += steps.size();
  }
}

//! `walked`: set when walks changed the layout (before anything else could refuse it).
void quadrangulate_in_place(PatchLayout& l, const QuadrangulateOptions& options, QuadrangulateReport& report, bool& walked) {
  if (options.merge)
    for (const auto& [a, b] : match_triangles(l, options)) {
      report.merged_across.push_back(detail::shared_curves(l, a, b).front());
      detail::merge_triangles_unchecked(l, a, b);
      ++report.pairs_merged;
    }
  if (options.merge && options.walk_triangles && !options.split_all) walk_left_over_triangles(l, options, report, walked);
  std::vector<char> split = curves_to_split(l);
  if (options.split_all)
    for (std::size_t k = 0; k < l.curves().size(); ++k) split[k] = l.curves()[k].alive ? 1 : 0;
  // The patches to split, as they are now, and their sides' split state.
  std::vector<PatchId> todo;
  for (std::size_t p = 0; p < l.patches().size(); ++p) {
    if (!l.patches()[p].alive) continue;
    const bool any = std::any_of(l.patches()[p].sides.begin(), l.patches()[p].sides.end(), [&](const PatchSide& s) { return split[s.curve.index()]; });
    if (any) todo.push_back(PatchId(p));
  }
  if (todo.empty()) return;
  // 1. A corner at the middle of every curve to split (the cut does not change: the paths stay).
  std::vector<char> is_middle;  // per corner
  const std::size_t n_curves = l.curves().size();
  for (std::size_t k = 0; k < n_curves; ++k) {
    if (!split[k]) continue;
    const CornerId c = l.split_curve(CurveId(k), middle_point(l, CurveId(k))).corner;
    is_middle.resize(l.corners().size(), 0);
    is_middle[c.index()] = 1;
  }
  is_middle.resize(l.corners().size(), 0);
  // 2. Routes inside each patch, all in one cut.
  const CutLayout cut = l.cut();
  detail::PatchRouter router(l, cut);
  std::vector<Crossing> crossings;
  std::vector<Star> stars;
  for (PatchId p : todo) {
    std::vector<CornerId> ms;
    for (const PatchSide& s : l.patch(p).sides) {
      const CornerId c = l.side_start(s);
      if (is_middle[c.index()]) ms.push_back(c);
    }
    std::vector<Vertex> vs;
    for (CornerId c : ms) vs.push_back(router.cut_vertex(l.corner(c).point));
    auto fail = [&](const std::string& why) { throw TopologyError(patch_name(p) + ": " + why); };
    // Large patches are searched first (A* along edges, near-linear); the Tutte embedding, which
    // cannot fail but costs a sparse solve over the patch, is the fallback and the way for small ones.
    router.select(p);
    const bool search_first = router.n_faces(p) > options.max_embedded_faces;
    bool embedded = false;
    auto embed = [&] {
      if (embedded) return;
      if (!router.embed(p)) fail("it is not a disk with one boundary loop");
      embedded = true;
      ++report.embedded_patches;
    };
    if (ms.size() == 2) {
      Chord chord = route_chord(router, p, vs[0], vs[1], l.corner(ms[0]).point, l.corner(ms[1]).point, options, report);
      if (!chord.disk) fail("it is not a disk with one boundary loop");
      if (chord.path.empty()) fail("no route between the middles of two opposite sides");
      crossings.push_back({p, ms[0], ms[1], std::move(chord.path)});
      ++report.quads_split_two;
    } else if (ms.size() == 3 || ms.size() == 4) {
      Star star{p, {}, ms, {}};
      if (search_first) {
        // Spokes along edges from the vertex nearest to all side middles.
        if (const Vertex c = router.search_centre(vs); c.valid()) {
          star.centre = router.base_point(c);
          std::vector<SurfacePoint> points;
          for (CornerId m : ms) points.push_back(l.corner(m).point);
          star.paths = router.search_spokes(c, vs, points);
        }
      }
      if (star.paths.empty()) {
        embed();
        const auto centre = router.centre(vs);
        if (!centre) fail("no mesh vertex inside the patch and no edge across it for its centre corner (the mesh is too coarse there)");
        star.centre = centre->point;
        for (std::size_t i = 0; i < ms.size(); ++i) {
          // Traced from the side's middle to the centre (which may be an edge point), then reversed.
          std::vector<SurfacePoint> spoke = router.route(vs[i], centre->cut_point, l.corner(ms[i]).point, centre->point);
          if (spoke.empty()) fail("no route from its centre to the middle of a side");
          std::reverse(spoke.begin(), spoke.end());
          star.paths.push_back(std::move(spoke));
        }
      }
      (ms.size() == 3 ? report.triangles_split : report.quads_split_four)++;
      stars.push_back(std::move(star));
    } else {
      fail(std::to_string(ms.size()) + " of its sides are split (expected 2, 3 or 4)");
    }
  }
  // 3. The new curves and patches.
  for (Crossing& c : crossings) detail::split_patch_along(l, c.patch, c.a, c.b, std::move(c.path));
  for (Star& s : stars) detail::split_patch_around(l, s.patch, s.centre, s.ms, std::move(s.paths));
}

}  // namespace

std::size_t doublet_corners(const PatchLayout& layout) {
  const CornerPatches around = corner_patches(layout);
  std::size_t n = 0;
  for (std::size_t c = 0; c < around.patches.size(); ++c)
    if (layout.corners()[c].alive && !around.on_boundary[c] && around.patches[c] == 2) ++n;
  return n;
}

QuadQuality quad_quality(const PatchLayout& layout) {
  QuadQuality q;
  std::vector<double> angles, ratios;
  for (const Patch& p : layout.patches()) {
    if (!p.alive || !p.is_quad()) continue;
    ++q.quads;
    const Shape s = shape_of(layout, p);
    for (double a : s.angles) angles.push_back(a * 180 / pi);
    const double lo = *std::min_element(s.lengths.begin(), s.lengths.end()), hi = *std::max_element(s.lengths.begin(), s.lengths.end());
    ratios.push_back(lo > 0 ? hi / lo : std::numeric_limits<double>::infinity());
  }
  if (q.quads == 0) return q;
  q.angle_min = *std::min_element(angles.begin(), angles.end());
  q.angle_max = *std::max_element(angles.begin(), angles.end());
  q.angle_median = median(angles);
  q.ratio_max = *std::max_element(ratios.begin(), ratios.end());
  q.ratio_median = median(ratios);
  return q;
}

namespace {

// The doublets of a layout the kept-in-three pairing's walks changed (they take a route that
// leaves one where they find no other): the two quads at each become one (their other four sides;
// the corner and its two curves go) when both far ends keep three patches or more, and the corner
// is not on a crease line (two or more mesh edges at it sharper than `crease_angle`: the crease
// may be what its curves follow). The merged quad keeps the smaller patch id. Returns the number
// of merges.
std::size_t merge_at_doublets(PatchLayout& l, double crease_angle) {
  const SurfaceMesh& m = l.base();
  const Creases creases = find_creases(m, crease_angle);
  auto on_crease_line = [&](const LayoutCorner& c) {
    return c.point.is_vertex() ? creases.degree[c.point.vertex.index()] >= 2 : creases.is_crease[m.edge(c.point.halfedge).index()] != 0;
  };
  std::size_t merged = 0;
  for (bool again = true; again;) {
    again = false;
    // Live curves per corner, as they are now.
    std::vector<std::vector<CurveId>> at(l.corners().size());
    for (std::size_t k = 0; k < l.curves().size(); ++k) {
      const Curve& c = l.curves()[k];
      if (!c.alive) continue;
      at[c.start.index()].push_back(CurveId(k));
      if (c.end != c.start) at[c.end.index()].push_back(CurveId(k));
    }
    for (std::size_t v = 0; v < at.size(); ++v) {
      if (!l.corners()[v].alive || at[v].size() != 2) continue;
      const Curve &k1 = l.curve(at[v][0]), &k2 = l.curve(at[v][1]);
      if (k1.on_mesh_boundary() || k2.on_mesh_boundary() || k1.start == k1.end || k2.start == k2.end) continue;
      const PatchId a = std::min(k1.left, k1.right), b = std::max(k1.left, k1.right);
      if (a == b || std::min(k2.left, k2.right) != a || std::max(k2.left, k2.right) != b) continue;
      if (!l.patch(a).is_quad() || !l.patch(b).is_quad() || detail::shared_curves(l, a, b).size() != 2) continue;
      if (on_crease_line(l.corners()[v])) continue;
      // The far ends lose a patch each: a doublet is not traded for another one.
      const CornerId ea = k1.start.index() == v ? k1.end : k1.start, eb = k2.start.index() == v ? k2.end : k2.start;
      if (ea == eb || at[ea.index()].size() < 4 || at[eb.index()].size() < 4) continue;
      // Each quad's other two sides, in order from the side after the pair: a's run from one far
      // end of the pair to the other, then b's back.
      auto rest = [&](PatchId p) {
        const auto& sides = l.patch(p).sides;
        std::size_t i = 0;
        auto shared = [&](std::size_t j) { return sides[j % 4].curve == at[v][0] || sides[j % 4].curve == at[v][1]; };
        while (i < 4 && !(shared(i) && shared(i + 1))) ++i;
        return i < 4 ? std::vector<PatchSide>{sides[(i + 2) % 4], sides[(i + 3) % 4]} : std::vector<PatchSide>{};
      };
      std::vector<PatchSide> quad = rest(a);
      for (const PatchSide& s : rest(b)) quad.push_back(s);
      if (quad.size() != 4) continue;
      std::vector<CornerId> ends;
      for (const PatchSide& s : quad) ends.push_back(l.side_start(s));
      std::sort(ends.begin(), ends.end());
      if (std::adjacent_find(ends.begin(), ends.end()) != ends.end()) continue;
      const CurveId c1 = at[v][0], c2 = at[v][1];
      l.remove_patch(b);
      l.set_sides(a, std::move(quad));
      l.remove_curve(c1);
      l.remove_curve(c2);
      l.remove_corner(CornerId(v));
      ++merged;
      again = true;
      break;
    }
  }
  return merged;
}

// One quadrangulation of `layout` with `options` (see quadrangulate): with walks, and without them
// when the walks' result is refused.
QuadrangulateReport quadrangulate_once(PatchLayout& layout, const QuadrangulateOptions& options, std::optional<CutLayout>* cut) {
  QuadrangulateReport report;
  for (const Patch& p : layout.patches())
    if (p.alive) (p.is_triangle() ? report.triangles_before : report.quads_before)++;
  report.before = quad_quality(layout);
  bool walked = false;
  auto run = [&](const QuadrangulateOptions& o) {
    apply_edit(layout, "quadrangulate", [&](PatchLayout& l) {
      report.pairs_merged = report.triangles_walked = report.triangles_to_boundary = report.quads_walked = report.triangles_split =
          report.quads_split_two = report.quads_split_four = report.smoothed = 0;
      report.merged_across.clear();
      report.embedded_patches = report.doublets_merged = 0;
      quadrangulate_in_place(l, o, report, walked);
      if (o.keep_corners_in_three && o.walk_triangles && walked) report.doublets_merged = merge_at_doublets(l, o.crease_angle);
    }, cut);
  };
  try {
    run(options);
  } catch (const EditRefused&) {
    // The walks may have made the layout invalid (a corner's curves crossing, ...): without them.
    // Refused with no walk done, the same run would be refused again.
    if (!walked) throw;
    QuadrangulateOptions plain = options;
    plain.walk_triangles = false;
    run(plain);
  }
  report.after = quad_quality(layout);
  report.quads_after = report.after.quads;
  report.doublet_corners = doublet_corners(layout);
  report.corners_kept_in_three = options.keep_corners_in_three;
  return report;
}

}  // namespace

QuadrangulateReport quadrangulate(PatchLayout& layout, const QuadrangulateOptions& options, std::optional<CutLayout>* cut) {
  constexpr double min_corner_angle = 2;  // degrees (QuadQuality)
  QuadrangulateOptions plain = options;
  plain.keep_corners_in_three = false;
  if (!options.keep_corners_in_three || !options.merge || options.split_all) return quadrangulate_once(layout, plain, cut);
  // With no triangle to pair both pairings give the same layout: one run.
  if (std::none_of(layout.patches().begin(), layout.patches().end(), [](const Patch& p) { return p.alive && p.is_triangle(); }))
    return quadrangulate_once(layout, options, cut);
  // Both pairings; the one that keeps every corner in three patches unless it splits more triangles
  // (each split runs strips through the quads beyond), its walks make a quad corner degenerate
  // (under min_corner_angle degrees where the other pairing has none) or it is refused.
  PatchLayout kept = layout;
  std::optional<CutLayout> kept_cut;
  std::optional<QuadrangulateReport> kept_report;
  try {
    kept_report = quadrangulate_once(kept, options, cut ? &kept_cut : nullptr);
  } catch (const EditRefused&) {
  }
  PatchLayout other = layout;
  std::optional<CutLayout> other_cut;
  QuadrangulateReport other_report;
  try {
    other_report = quadrangulate_once(other, plain, cut ? &other_cut : nullptr);
  } catch (const EditRefused&) {
    if (!kept_report) throw;
    other_report.triangles_split = std::numeric_limits<std::size_t>::max();
  }
  // Few extra patches for the doublets it avoids (QuadrangulateOptions::patches_per_doublet).
  const auto cheap = [&](const QuadrangulateReport& k) {
    const std::size_t doublets = other_report.doublet_corners;
    return k.doublet_corners < doublets &&
           k.quads_after <= other_report.quads_after + QuadrangulateOptions::patches_per_doublet * (doublets - k.doublet_corners);
  };
  const bool keep = kept_report && (kept_report->triangles_split <= other_report.triangles_split || cheap(*kept_report)) &&
                    !(kept_report->after.angle_min < min_corner_angle && other_report.after.angle_min >= min_corner_angle);
  layout = std::move(keep ? kept : other);
  if (cut) *cut = std::move(keep ? kept_cut : other_cut);
  return keep ? *kept_report : other_report;
}

QuadrangulateReport subdivide_layout(PatchLayout& layout, QuadrangulateOptions options, std::optional<CutLayout>* cut) {
  options.merge = false;
  options.split_all = true;
  // Room for the middles of the curves that cross a single face: a finer mesh around them; and
  // when a patch has no vertex inside for its centre, a finer mesh along every curve (twice at most).
  std::vector<CurveId> around = curves_crossing_single_face(layout);
  PatchLayout finer;
  for (int pass = 0;; ++pass) {
    if (!around.empty()) finer = refine_layout_mesh(pass == 0 ? layout : finer, around);
    PatchLayout& target = around.empty() ? layout : finer;
    try {
      const QuadrangulateReport report = quadrangulate(target, options, cut);  // refused: `target` and `cut` are unchanged
      if (!around.empty()) layout = std::move(finer);
      return report;
    } catch (const EditRefused&) {
      if (pass == 2) throw;
      if (around.empty()) finer = layout;
      around.clear();
      for (std::size_t k = 0; k < finer.curves().size(); ++k)
        if (finer.curves()[k].alive) around.push_back(CurveId(k));
    }
  }
}

}  // namespace meshfit

#include "meshfit/layout/quadrangulate.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <numeric>
#include <tuple>

#include "meshfit/layout/detail/matching.h"
#include "meshfit/layout/detail/patch_surgery.h"
#include "meshfit/layout/merge_patches.h"
#include "meshfit/layout/refine_layout.h"
#include "meshfit/segmentation/cut_mesh.h"

namespace meshfit {
namespace {

constexpr double pi = 3.14159265358979323846;

double path_length(const SurfaceMesh& m, const std::vector<SurfacePoint>& path) {
  double total = 0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) total += (path[i + 1].position(m) - path[i].position(m)).norm();
  return total;
}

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
};

// How far from a good quad the merge of triangles a and b (sharing curve k) would be: the corner
// angles' distance from 90 degrees (radians) plus the log of the side-length ratio.
double merge_score(const PatchLayout& l, PatchId a, PatchId b, CurveId k) {
  std::vector<double> angles, lengths;
  for (PatchId p : {a, b}) {
    const Patch& patch = l.patch(p);
    const Shape s = shape_of(l, patch);
    std::size_t i = 0;
    while (patch.sides[i].curve != k) ++i;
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

// A maximum matching of adjacent triangles: preferred then best-shaped pairs first, enlarged by
// augmenting paths that leave the preferred pairs as they are.
std::vector<std::pair<PatchId, PatchId>> match_triangles(const PatchLayout& l, const QuadrangulateOptions& options) {
  std::vector<Candidate> candidates;
  std::vector<std::vector<std::int32_t>> adjacent(l.patches.size());
  for (std::size_t ps = 0; ps < l.patches.size(); ++ps) {
    const Patch& p = l.patches[ps];
    if (!p.alive || !p.is_triangle()) continue;
    for (const PatchSide& s : p.sides) {
      const Curve& c = l.curve(s.curve);
      const PatchId other = s.forward ? c.right : c.left;
      if (!other.valid() || other.index() <= ps || !l.patch(other).alive || !l.patch(other).is_triangle()) continue;
      if (detail::shared_curves(l, PatchId(ps), other).size() != 1) continue;
      const bool preferred = options.prefer_merge_across && options.prefer_merge_across(l, s.curve);
      candidates.push_back({preferred, merge_score(l, PatchId(ps), other, s.curve), PatchId(ps), other});
      adjacent[ps].push_back(other.value());
      adjacent[other.index()].push_back(static_cast<std::int32_t>(ps));
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    return x.preferred != y.preferred ? x.preferred : x.score < y.score;
  });
  std::vector<std::int32_t> mate(l.patches.size(), -1);
  std::vector<char> locked(l.patches.size(), 0);  // matched as preferred: augmenting paths leave them
  for (const Candidate& c : candidates)
    if (mate[c.a.index()] < 0 && mate[c.b.index()] < 0) {
      mate[c.a.index()] = c.b.value();
      mate[c.b.index()] = c.a.value();
      locked[c.a.index()] = locked[c.b.index()] = c.preferred;
    }
  // Then to a maximum matching by augmenting paths, through odd cycles of triangles too (a
  // triangle left over costs a strip of splits through the quads beyond it).
  detail::maximum_matching(adjacent, mate, locked);
  std::vector<std::pair<PatchId, PatchId>> pairs;
  for (std::size_t p = 0; p < mate.size(); ++p)
    if (mate[p] > static_cast<std::int32_t>(p)) pairs.emplace_back(PatchId(p), PatchId(mate[p]));
  return pairs;
}

// --- (b) strips

// The curves to split: every side of a left-over triangle, carried to the opposite side of each quad.
std::vector<char> curves_to_split(const PatchLayout& l) {
  std::vector<char> split(l.curves.size(), 0);
  std::deque<CurveId> queue;
  auto mark = [&](CurveId k) {
    if (split[k.index()]) return;
    split[k.index()] = 1;
    queue.push_back(k);
  };
  for (const Patch& p : l.patches)
    if (p.alive && p.is_triangle())
      for (const PatchSide& s : p.sides) mark(s.curve);
  while (!queue.empty()) {
    const CurveId k = queue.front();
    queue.pop_front();
    const Curve& c = l.curve(k);
    for (PatchId p : {c.left, c.right}) {
      if (!p.valid() || !l.patch(p).is_quad()) continue;
      const auto& sides = l.patch(p).sides;
      std::size_t i = 0;
      while (sides[i].curve != k) ++i;
      mark(sides[(i + 2) % 4].curve);
    }
  }
  return split;
}

// The index of the point of k's snapped path nearest its arc-length middle, inserting the middle of
// the edge when the path is one segment along an edge. The path is replaced by its snapped form.
std::size_t middle_point(PatchLayout& l, CurveId k) {
  const SurfaceMesh& m = l.base();
  Curve& c = l.curves[k.index()];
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
  c.path = std::move(path);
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

void quadrangulate_in_place(PatchLayout& l, const QuadrangulateOptions& options, QuadrangulateReport& report) {
  if (options.merge)
    for (const auto& [a, b] : match_triangles(l, options)) {
      report.merged_across.push_back(detail::shared_curves(l, a, b).front());
      detail::merge_triangles_unchecked(l, a, b);
      ++report.pairs_merged;
    }
  std::vector<char> split = curves_to_split(l);
  if (options.split_all)
    for (std::size_t k = 0; k < l.curves.size(); ++k) split[k] = l.curves[k].alive ? 1 : 0;
  // The patches to split, as they are now, and their sides' split state.
  std::vector<PatchId> todo;
  for (std::size_t p = 0; p < l.patches.size(); ++p) {
    if (!l.patches[p].alive) continue;
    const bool any = std::any_of(l.patches[p].sides.begin(), l.patches[p].sides.end(), [&](const PatchSide& s) { return split[s.curve.index()]; });
    if (any) todo.push_back(PatchId(p));
  }
  if (todo.empty()) return;
  // 1. A corner at the middle of every curve to split (the cut does not change: the paths stay).
  std::vector<char> is_middle;  // per corner
  const std::size_t n_curves = l.curves.size();
  for (std::size_t k = 0; k < n_curves; ++k) {
    if (!split[k]) continue;
    const CornerId c = detail::split_curve(l, CurveId(k), middle_point(l, CurveId(k)));
    is_middle.resize(l.corners.size(), 0);
    is_middle[c.index()] = 1;
  }
  is_middle.resize(l.corners.size(), 0);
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
      const SurfacePoint &xa = l.corner(ms[0]).point, &xb = l.corner(ms[1]).point;
      std::vector<SurfacePoint> path;
      if (search_first) path = router.search(vs[0], vs[1], xa, xb);
      if (path.empty()) {
        embed();
        path = router.route(vs[0], SurfacePoint::at_vertex(vs[1]), xa, xb);
      }
      if (path.empty()) fail("no route between the middles of two opposite sides");
      if (options.smooth)
        if (std::vector<SurfacePoint> smooth = router.smoothed(vs[0], vs[1], path, options.max_length_ratio); !smooth.empty()) {
          path = std::move(smooth);
          ++report.smoothed;
        }
      crossings.push_back({p, ms[0], ms[1], std::move(path)});
      ++report.quads_split_two;
    } else if (ms.size() == 3 || ms.size() == 4) {
      Star star{p, {}, ms, {}};
      if (search_first) {
        // Spokes one after the other from the vertex nearest to all side middles, each keeping off
        // the ones before (vertex-disjoint paths in a disk leave the centre in the boundary's order).
        // A spoke hugging the boundary can shut a later one out: each spoke is tried first in turn.
        if (const Vertex c = router.search_centre(vs); c.valid()) {
          star.centre = router.base_point(c);
          std::vector<char> blocked;
          for (std::size_t first = 0; first < ms.size() && star.paths.empty(); ++first) {
            blocked.assign(router.n_cut_vertices(), 0);
            blocked[c.index()] = 1;
            std::vector<std::vector<SurfacePoint>> paths(ms.size());
            bool ok = true;
            for (std::size_t j = 0; j < ms.size() && ok; ++j) {
              const std::size_t i = (first + j) % ms.size();
              paths[i] = router.search(c, vs[i], star.centre, l.corner(ms[i]).point, &blocked);
              ok = !paths[i].empty();
            }
            if (ok) star.paths = std::move(paths);
          }
        }
        if (star.paths.size() != ms.size()) star.paths.clear();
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

QuadQuality quad_quality(const PatchLayout& layout) {
  QuadQuality q;
  std::vector<double> angles, ratios;
  for (const Patch& p : layout.patches) {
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

QuadrangulateReport quadrangulate(PatchLayout& layout, const QuadrangulateOptions& options, std::optional<CutLayout>* cut) {
  QuadrangulateReport report;
  for (const Patch& p : layout.patches)
    if (p.alive) (p.is_triangle() ? report.triangles_before : report.quads_before)++;
  report.before = quad_quality(layout);
  apply_edit(layout, "quadrangulate", [&](PatchLayout& l) {
    report.pairs_merged = report.triangles_split = report.quads_split_two = report.quads_split_four = report.smoothed = 0;
    report.merged_across.clear();
    report.embedded_patches = 0;
    quadrangulate_in_place(l, options, report);
  }, cut);
  report.after = quad_quality(layout);
  report.quads_after = report.after.quads;
  return report;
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
      for (std::size_t k = 0; k < finer.curves.size(); ++k)
        if (finer.curves[k].alive) around.push_back(CurveId(k));
    }
  }
}

}  // namespace meshfit

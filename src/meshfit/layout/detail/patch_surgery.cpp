#include "meshfit/layout/detail/patch_surgery.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "meshfit/core/assert.h"
#include "meshfit/layout/cut_mesh.h"
#include "meshfit/layout/plane_walk.h"

namespace meshfit::detail {

std::optional<std::size_t> side_starting_at(const PatchLayout& layout, PatchId p, CornerId c) {
  const auto& sides = layout.patch(p).sides;
  for (std::size_t i = 0; i < sides.size(); ++i)
    if (layout.side_start(sides[i]) == c) return i;
  return std::nullopt;
}

namespace {

// The sides of p from the one starting at index `from` up to (not including) the one at `to`, cyclically.
std::vector<PatchSide> sides_between(const std::vector<PatchSide>& sides, std::size_t from, std::size_t to) {
  std::vector<PatchSide> out;
  for (std::size_t i = from; i != to || out.empty(); i = (i + 1) % sides.size()) out.push_back(sides[i]);
  return out;
}

std::size_t side_index(const PatchLayout& layout, PatchId p, CornerId c) {
  const auto i = side_starting_at(layout, p, c);
  MESHFIT_ENSURE(i.has_value(), "patch " << p.value() << " has no side starting at corner " << c.value());
  return *i;
}

}  // namespace

std::pair<PatchId, CurveId> split_patch_along(PatchLayout& layout, PatchId p, CornerId a, CornerId b, std::vector<SurfacePoint> path) {
  const std::vector<PatchSide> sides = layout.patch(p).sides;
  const std::size_t ia = side_index(layout, p, a), ib = side_index(layout, p, b);
  std::reverse(path.begin(), path.end());
  const CurveId q = layout.add_curve(b, a, std::move(path));
  std::vector<PatchSide> first = sides_between(sides, ia, ib), second = sides_between(sides, ib, ia);
  first.push_back({q, true});
  second.push_back({q, false});
  layout.set_sides(p, std::move(first));
  const PatchId other = layout.add_patch(std::move(second));
  return {other, q};
}

void split_patch_around(PatchLayout& layout, PatchId p, const SurfacePoint& centre, const std::vector<CornerId>& ms,
                        std::vector<std::vector<SurfacePoint>> paths) {
  const std::vector<PatchSide> sides = layout.patch(p).sides;
  const CornerId c = layout.add_corner(centre);
  std::vector<CurveId> spokes;
  std::vector<std::size_t> at;
  for (std::size_t i = 0; i < ms.size(); ++i) {
    spokes.push_back(layout.add_curve(c, ms[i], std::move(paths[i])));
    at.push_back(side_index(layout, p, ms[i]));
  }
  const std::size_t n = ms.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t prev = (i + n - 1) % n;
    std::vector<PatchSide> piece = sides_between(sides, at[prev], at[i]);
    piece.push_back({spokes[i], false});
    piece.push_back({spokes[prev], true});
    if (i == 0) layout.set_sides(p, std::move(piece));
    else layout.add_patch(std::move(piece));
  }
}

PatchRouter::PatchRouter(const PatchLayout& layout, const CutLayout& cut)
    : layout_(layout),
      cut_(cut),
      base_point_(cut.mesh.n_vertices()),
      on_curve_(cut.mesh.n_vertices(), 0),
      faces_of_patch_(layout.patches().size()),
      embedding_(cut.mesh) {
  const SurfaceMesh& base = layout.base();
  for (std::size_t v = 0; v < base.n_vertices(); ++v) base_point_[v] = SurfacePoint::at_vertex(Vertex(v));
  for (std::size_t k = 0; k < layout.curves().size(); ++k) {
    if (!layout.curves()[k].alive) continue;
    const std::vector<SurfacePoint> snapped = snap_path(base, layout.curves()[k].path, CutOptions{}.snap_fraction);
    const auto& chain = cut.curve_vertices[k];
    MESHFIT_ENSURE(snapped.size() == chain.size(), "curve " << k << ": its cut chain does not match its path");
    for (std::size_t i = 0; i < chain.size(); ++i) {
      base_point_[chain[i].index()] = snapped[i];
      on_curve_[chain[i].index()] = 1;
      if (!snapped[i].is_vertex()) at_edge_point_[{base.edge(snapped[i].halfedge).value(), snapped[i].t}] = chain[i];
    }
  }
  for (std::size_t f = 0; f < cut.mesh.n_faces(); ++f) faces_of_patch_[cut.face_patch[f].index()].push_back(Face(f));
}

bool PatchRouter::embed(PatchId p) {
  embedded_ = p;
  return embedding_.embed(faces_of_patch_[p.index()], [&](Face f) { return cut_.face_patch[f.index()] == p; });
}

Vertex PatchRouter::cut_vertex(const SurfacePoint& point) const {
  const SurfaceMesh& base = layout_.base();
  const SurfacePoint p = snap_point(base, point, CutOptions{}.snap_fraction);
  if (p.is_vertex()) return p.vertex;
  const auto it = at_edge_point_.find({base.edge(p.halfedge).value(), p.t});
  return it == at_edge_point_.end() ? Vertex() : it->second;
}

std::vector<std::vector<SurfacePoint>> PatchRouter::search_spokes(Vertex centre, const std::vector<Vertex>& targets,
                                                                  const std::vector<SurfacePoint>& target_points) const {
  const SurfacePoint& from = base_point_[centre.index()];
  std::vector<char> blocked;
  for (std::size_t first = 0; first < targets.size(); ++first) {
    blocked.assign(n_cut_vertices(), 0);
    blocked[centre.index()] = 1;
    std::vector<std::vector<SurfacePoint>> paths(targets.size());
    bool ok = true;
    for (std::size_t j = 0; j < targets.size() && ok; ++j) {
      const std::size_t i = (first + j) % targets.size();
      paths[i] = search(centre, targets[i], from, target_points[i], &blocked);
      ok = !paths[i].empty();
    }
    if (ok) return paths;
  }
  return {};
}

std::optional<PatchRouter::Centre> PatchRouter::centre(const std::vector<Vertex>& targets) const {
  Vec2 mid = Vec2::Zero();
  for (Vertex t : targets) mid += embedding_.uv(t);
  mid /= static_cast<double>(std::max<std::size_t>(1, targets.size()));
  std::optional<Centre> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (Vertex v : embedding_.inner_vertices()) {
    if (on_curve_[v.index()] || !base_point_[v.index()].is_vertex()) continue;
    const double d = (embedding_.uv(v) - mid).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = Centre{SurfacePoint::at_vertex(v), base_point_[v.index()]};
    }
  }
  if (best) return best;
  // No inner vertex: the middle of an inner edge that is part of a base edge, away from its ends.
  const double snap = CutOptions{}.snap_fraction;
  const SurfaceMesh& m = cut_.mesh;
  for (Face f : faces_of_patch_[embedded_.index()])
    for (int i = 0; i < 3; ++i) {
      const Halfedge h = m.halfedge(f, i);
      const Halfedge o = m.opposite(h);
      if (!o.valid() || cut_.face_patch[m.face(o).index()] != embedded_ || h.index() > o.index()) continue;
      // A spoke to a target at an end of the edge would run along the edge instead of crossing it.
      const bool at_target = std::any_of(targets.begin(), targets.end(), [&](Vertex t) { return t == m.from_vertex(h) || t == m.to_vertex(h); });
      if (at_target) continue;
      const SurfacePoint q = SurfacePoint::on_edge(h, 0.5);
      const std::optional<SurfacePoint> b = to_base(q);
      if (!b || b->is_vertex() || b->t <= snap || b->t >= 1 - snap) continue;
      const double d = (embedding_.uv(q) - mid).squaredNorm();
      if (d < best_d) {
        best_d = d;
        best = Centre{q, canonical_point(layout_.base(), *b)};
      }
    }
  return best;
}

std::vector<SurfacePoint> PatchRouter::search(Vertex from, Vertex to, const SurfacePoint& from_point, const SurfacePoint& to_point,
                                              std::vector<char>* blocked) const {
  const SurfaceMesh& m = cut_.mesh;
  const PatchId p = embedded_;
  const double inf = std::numeric_limits<double>::infinity();
  if (dist_.size() != m.n_vertices()) {
    dist_.assign(m.n_vertices(), inf);
    parent_.assign(m.n_vertices(), -1);
  }
  for (std::int32_t v : touched_) {
    dist_[static_cast<std::size_t>(v)] = inf;
    parent_[static_cast<std::size_t>(v)] = -1;
  }
  touched_.clear();
  const Vec3 goal = m.position(to);
  using Item = std::pair<double, std::int32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  dist_[from.index()] = 0;
  touched_.push_back(from.value());
  queue.emplace((m.position(from) - goal).norm(), from.value());
  while (!queue.empty()) {
    const Vertex u(queue.top().second);
    const double f = queue.top().first;
    queue.pop();
    if (u == to) break;
    if (f > dist_[u.index()] + (m.position(u) - goal).norm() * (1 + 1e-12)) continue;  // stale
    m.for_each_outgoing(u, [&](Halfedge h) {
      if (cut_.face_patch[m.face(h).index()] != p) return;
      const Vertex w = m.to_vertex(h);
      if (w != to && (on_curve_[w.index()] || (blocked && (*blocked)[w.index()]))) return;
      const double nd = dist_[u.index()] + (m.position(w) - m.position(u)).norm();
      if (!(nd < dist_[w.index()])) return;
      if (!std::isfinite(dist_[w.index()])) touched_.push_back(w.value());
      dist_[w.index()] = nd;
      parent_[w.index()] = u.value();
      queue.emplace(nd + (m.position(w) - goal).norm(), w.value());
    });
  }
  if (!std::isfinite(dist_[to.index()])) return {};
  std::vector<SurfacePoint> traced;
  for (std::int32_t v = to.value(); v >= 0; v = parent_[static_cast<std::size_t>(v)]) {
    traced.push_back(SurfacePoint::at_vertex(Vertex(v)));
    if (Vertex(v) == from) break;
  }
  std::reverse(traced.begin(), traced.end());
  if (blocked)
    for (std::size_t i = 1; i + 1 < traced.size(); ++i) (*blocked)[traced[i].vertex.index()] = 1;
  return to_base_path(traced, from_point, to_point);
}

Vertex PatchRouter::search_centre(const std::vector<Vertex>& targets) const {
  const SurfaceMesh& m = cut_.mesh;
  Vertex best;
  double best_d = std::numeric_limits<double>::infinity();
  for (Face f : faces_of_patch_[embedded_.index()])
    for (int i = 0; i < 3; ++i) {
      const Vertex v = m.from_vertex(m.halfedge(f, i));
      if (on_curve_[v.index()]) continue;
      double d = 0;
      for (Vertex t : targets) d = std::max(d, (m.position(v) - m.position(t)).squaredNorm());
      if (d < best_d || (d == best_d && v.index() < best.index())) {
        best_d = d;
        best = v;
      }
    }
  return best;
}

std::optional<SurfacePoint> PatchRouter::to_base(const SurfacePoint& q) const {
  if (q.is_vertex()) return base_point_[q.vertex.index()];
  const SurfaceMesh& base = layout_.base();
  const SurfaceMesh& m = cut_.mesh;
  const SurfacePoint &u = base_point_[m.from_vertex(q.halfedge).index()], &v = base_point_[m.to_vertex(q.halfedge).index()];
  const Face f = cut_.face_origin[m.face(q.halfedge).index()];
  auto param = [&](const SurfacePoint& x, Halfedge h) -> std::optional<double> {
    if (x.is_vertex()) {
      if (x.vertex == base.from_vertex(h)) return 0.0;
      if (x.vertex == base.to_vertex(h)) return 1.0;
      return std::nullopt;
    }
    if (base.edge(x.halfedge) != base.edge(h)) return std::nullopt;
    return x.halfedge == h ? x.t : 1 - x.t;
  };
  for (int i = 0; i < 3; ++i) {
    const Halfedge h = base.halfedge(f, i);
    const auto tu = param(u, h), tv = param(v, h);
    if (!tu || !tv) continue;
    const double t = (1 - q.t) * *tu + q.t * *tv;
    if (t <= 0) return SurfacePoint::at_vertex(base.from_vertex(h));
    if (t >= 1) return SurfacePoint::at_vertex(base.to_vertex(h));
    return SurfacePoint::on_edge(h, t);
  }
  return std::nullopt;  // a cut edge inside a base face
}

std::vector<SurfacePoint> PatchRouter::route(Vertex from, const SurfacePoint& to, const SurfacePoint& from_point,
                                             const SurfacePoint& to_point) const {
  const PatchId p = embedded_;
  return to_base_path(embedding_.trace(from, to, [&](Face f) { return cut_.face_patch[f.index()] == p; }), from_point, to_point);
}


std::vector<SurfacePoint> PatchRouter::smoothed(Vertex from, Vertex to, const std::vector<SurfacePoint>& path, double max_length_ratio) const {
  const SurfaceMesh& base = layout_.base();
  if (path.size() < 3) return {};
  // The middle point by arc length, and the mean surface normal at the ends.
  const double total = path_length(base, path);
  double acc = 0;
  std::size_t mid = 1;
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    acc += (path[i].position(base) - path[i - 1].position(base)).norm();
    if (acc <= total / 2) mid = i;
  }
  Vec3 normal = Vec3::Zero();
  std::vector<Face> faces;
  for (const SurfacePoint& end : {path.front(), path.back()}) {
    faces_containing(base, end, faces);
    for (Face f : faces) normal += base.face_area(f) * base.face_normal(f);
  }
  const Vec3 a = path.front().position(base), b = path.back().position(base);
  std::vector<std::pair<Vec3, Vec3>> planes;
  if (const auto plane = plane_through(a, b, path[mid].position(base)); plane && !(std::abs(plane->second.dot(normal.normalized())) > 0.9))
    planes.push_back(*plane);
  if (const auto plane = plane_through(a, b, a + normal.normalized() * (b - a).norm())) planes.push_back(*plane);
  const PatchId p = embedded_;
  PlaneWalkOptions o;
  o.allowed = [&](Face f) { return cut_.face_patch[f.index()] == p; };
  for (const auto& [origin, n] : planes) {
    std::vector<SurfacePoint> curve = to_base_path(walk_plane(cut_.mesh, from, to, origin, n, o).points, path.front(), path.back());
    if (!curve.empty() && path_length(base, curve) <= max_length_ratio * total) return curve;
  }
  return {};
}

std::vector<SurfacePoint> PatchRouter::to_base_path(const std::vector<SurfacePoint>& traced, const SurfacePoint& from_point,
                                                    const SurfacePoint& to_point) const {
  const SurfaceMesh& base = layout_.base();
  if (traced.size() < 2) return {};
  const double snap = CutOptions{}.snap_fraction;
  std::vector<SurfacePoint> out = {from_point};
  for (std::size_t i = 1; i + 1 < traced.size(); ++i) {
    const SurfacePoint& q = traced[i];
    if (q.is_vertex() && on_curve_[q.vertex.index()]) return {};  // touches the patch's boundary
    std::optional<SurfacePoint> b = to_base(q);
    if (!b) continue;
    if (!b->is_vertex() && (b->t <= snap || b->t >= 1 - snap)) {
      // The cut would move it onto the vertex: fine unless a curve runs there, then keep it off.
      const Vertex near = b->t <= snap ? base.from_vertex(b->halfedge) : base.to_vertex(b->halfedge);
      if (on_curve_[near.index()]) b->t = b->t <= snap ? 1.5 * snap : 1 - 1.5 * snap;
      else b = SurfacePoint::at_vertex(near);
    }
    b = canonical_point(base, *b);
    if (!same_point(base, out.back(), *b)) out.push_back(*b);
  }
  if (same_point(base, out.back(), to_point) && out.size() > 1) out.pop_back();
  out.push_back(to_point);
  return out;
}

}  // namespace meshfit::detail

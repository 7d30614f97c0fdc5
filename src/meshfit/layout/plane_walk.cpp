#include "meshfit/layout/plane_walk.h"

#include <algorithm>
#include <cmath>

namespace meshfit {

std::optional<std::pair<Vec3, Vec3>> plane_through(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  const double scale = std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), (c - b).squaredNorm()});
  if (!(n.norm() > 1e-9 * scale)) return std::nullopt;
  return std::make_pair(a, Vec3(n.normalized()));
}

namespace {

class Walker {
 public:
  // `value(v)`: the function whose zero set is followed, already snapped to exactly 0 near it.
  Walker(const SurfaceMesh& mesh, std::function<double(Vertex)> value, const PlaneWalkOptions& options)
      : mesh_(mesh), value_(std::move(value)), options_(options) {}

  double side(Vertex v) const { return value_(v); }

  bool allowed(Face f) const { return !options_.allowed || options_.allowed(f); }

  // The point where the plane crosses the halfedge h (its ends on opposite sides).
  SurfacePoint crossing(Halfedge h) const {
    const double da = side(mesh_.from_vertex(h)), db = side(mesh_.to_vertex(h));
    return SurfacePoint::on_edge(h, da / (da - db));
  }

  // Ways to leave vertex v inside the plane: for each face around v, the opposite edge's crossing
  // or an opposite vertex on the plane.
  struct Exit {
    Face face;
    SurfacePoint point;
  };
  std::vector<Exit> exits_from_vertex(Vertex v, Face came_from) const {
    std::vector<Exit> out;
    mesh_.for_each_outgoing(v, [&](Halfedge h) {
      const Face f = mesh_.face(h);
      if (f == came_from) return;
      const Halfedge opp = mesh_.next(h);  // the edge of f opposite v
      const Vertex p = mesh_.from_vertex(opp), q = mesh_.to_vertex(opp);
      const double dp = side(p), dq = side(q);
      if (dp == 0) out.push_back({f, SurfacePoint::at_vertex(p)});
      if (dq == 0) out.push_back({f, SurfacePoint::at_vertex(q)});
      if ((dp < 0 && dq > 0) || (dp > 0 && dq < 0)) out.push_back({f, crossing(opp)});
    });
    return out;
  }

  // Ways to leave a point inside edge h in the plane: into each face of the edge, out through the
  // face's other crossed edge or its vertex on the plane.
  std::vector<Exit> exits_from_edge_point(Halfedge h) const {
    std::vector<Exit> out;
    for (const Halfedge in : {h, mesh_.opposite(h)}) {
      if (!in.valid()) continue;
      const double da = side(mesh_.from_vertex(in)), db = side(mesh_.to_vertex(in));
      if ((da < 0 && db > 0) || (da > 0 && db < 0)) out.push_back(exit_through(in));
    }
    return out;
  }

  // Entering face(in) across the edge `in` (whose ends are on opposite sides): where the plane leaves it.
  Exit exit_through(Halfedge in) const {
    const Face f = mesh_.face(in);
    const Vertex w = mesh_.to_vertex(mesh_.next(in));  // the vertex of f off the entry edge
    const double dw = side(w);
    Exit next{f, {}};
    if (dw == 0) {
      next.point = SurfacePoint::at_vertex(w);
    } else {
      const Halfedge e1 = mesh_.next(in), e2 = mesh_.prev(in);
      const double d_in_from = side(mesh_.from_vertex(in));
      // The exit edge joins w to the end of the entry edge on the other side.
      next.point = (d_in_from > 0) != (dw > 0) ? crossing(e2) : crossing(e1);
    }
    return next;
  }

  // Continues the walk from `first` (leaving `start` through face `first.face`) until `end`.
  PlaneWalkResult follow(const SurfacePoint& start, const SurfacePoint& end, Exit first) const {
    const Vertex b = end.is_vertex() ? end.vertex : Vertex();
    const Vertex a = start.is_vertex() ? start.vertex : Vertex();
    PlaneWalkResult r;
    std::vector<SurfacePoint> pts = {start};
    Exit cur = first;
    const std::size_t max_steps = options_.max_steps ? options_.max_steps : 4 * mesh_.n_faces() + 16;
    for (std::size_t step = 0; step < max_steps; ++step) {
      if (!allowed(cur.face)) {
        r.failure = "the plane leaves the allowed faces";
        return r;
      }
      if (!end.is_vertex() && !cur.point.is_vertex() && mesh_.edge(cur.point.halfedge) == mesh_.edge(end.halfedge)) {
        pts.push_back(end);  // the zero set crosses the end edge at the end point (up to rounding)
        r.points = std::move(pts);
        return r;
      }
      if (!start.is_vertex() && !cur.point.is_vertex() && mesh_.edge(cur.point.halfedge) == mesh_.edge(start.halfedge)) {
        r.failure = "the plane curve closes on itself before reaching the end";
        return r;
      }
      pts.push_back(cur.point);
      if (cur.point.is_vertex()) {
        if (cur.point.vertex == b) {
          r.points = std::move(pts);
          return r;
        }
        if (cur.point.vertex == a) {
          r.failure = "the plane curve closes on itself before reaching the end";
          return r;
        }
        // Through a vertex: take the exit that does not turn back into the faces just left.
        const auto exits = exits_from_vertex(cur.point.vertex, cur.face);
        const Vec3 here = mesh_.position(cur.point.vertex);
        const Vec3 back = pts[pts.size() - 2].position(mesh_);
        const Exit* best = nullptr;
        double best_score = -2;
        for (const Exit& e : exits) {
          const Vec3 d = (e.point.position(mesh_) - here).normalized();
          const double score = -d.dot((back - here).normalized());
          if (score > best_score) {
            best_score = score;
            best = &e;
          }
        }
        if (!best) {
          r.failure = "the plane curve ends at a vertex";
          return r;
        }
        cur = *best;
        continue;
      }
      // Across an edge: into the neighbouring face, out through its other crossed edge or vertex.
      const Halfedge h = cur.point.halfedge;
      const Halfedge in = mesh_.face(h) == cur.face ? mesh_.opposite(h) : h;
      if (!in.valid()) {
        r.failure = "the plane curve runs into the mesh boundary";
        return r;
      }
      cur = exit_through(in);
    }
    r.failure = "the plane walk did not reach the end";
    return r;
  }

 private:
  const SurfaceMesh& mesh_;
  std::function<double(Vertex)> value_;
  const PlaneWalkOptions& options_;
};

}  // namespace

PlaneWalkResult walk_zero_set(const SurfaceMesh& mesh, Vertex a, const SurfacePoint& end, const std::function<double(Vertex)>& value,
                              const PlaneWalkOptions& options) {
  return walk_zero_set(mesh, SurfacePoint::at_vertex(a), end, value, options);
}

PlaneWalkResult walk_zero_set(const SurfaceMesh& mesh, const SurfacePoint& start, const SurfacePoint& end,
                              const std::function<double(Vertex)>& value, const PlaneWalkOptions& options) {
  const Walker walker(mesh, value, options);
  auto exits = start.is_vertex() ? walker.exits_from_vertex(start.vertex, Face()) : walker.exits_from_edge_point(start.halfedge);
  const Vec3 pa = start.position(mesh), towards = end.position(mesh) - pa;
  std::stable_sort(exits.begin(), exits.end(), [&](const auto& x, const auto& y) {
    return (x.point.position(mesh) - pa).dot(towards) > (y.point.position(mesh) - pa).dot(towards);
  });
  PlaneWalkResult last;
  last.failure = "the curve does not leave the start vertex";
  for (const auto& e : exits) {
    PlaneWalkResult r = walker.follow(start, end, e);
    if (r.ok()) return r;
    last = std::move(r);
  }
  return last;
}

PlaneWalkResult walk_plane(const SurfaceMesh& mesh, Vertex a, Vertex b, const Vec3& origin, const Vec3& normal,
                           const PlaneWalkOptions& options) {
  return walk_plane(mesh, SurfacePoint::at_vertex(a), SurfacePoint::at_vertex(b), origin, normal, options);
}

PlaneWalkResult walk_plane(const SurfaceMesh& mesh, const SurfacePoint& a, const SurfacePoint& b, const Vec3& origin,
                           const Vec3& normal, const PlaneWalkOptions& options) {
  // Signed distance to the plane, with vertices within a small fraction of their edge lengths set to 0.
  auto value = [&](Vertex v) {
    const double d = (mesh.position(v) - origin).dot(normal);
    double len = 0;
    int n = 0;
    mesh.for_each_outgoing(v, [&](Halfedge h) {
      len += (mesh.position(mesh.to_vertex(h)) - mesh.position(v)).norm();
      ++n;
    });
    const double tol = options.on_plane_fraction * (n ? len / n : 1.0);
    return std::abs(d) <= tol ? 0.0 : d;
  };
  return walk_zero_set(mesh, a, b, value, options);
}

}  // namespace meshfit

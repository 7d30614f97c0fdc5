#include "meshfit/layout/edit_corner.h"

#include <algorithm>
#include <limits>
#include <map>
#include <optional>

#include "meshfit/layout/detail/curve_cut.h"
#include "meshfit/layout/detail/edit_routing.h"
#include "meshfit/layout/plane_walk.h"

namespace meshfit {
namespace {

using detail::CandidatePlane;
using detail::corner_point;

constexpr const char* op = "move_corner";

std::string str(std::size_t i) { return std::to_string(i); }
template <class Tag>
std::string str(Id<Tag> id) {
  return std::to_string(id.value());
}

// The curves at a corner in their order around it, and the patches around it. Around an interior
// corner the curves form a cycle; around a boundary corner a fan from the boundary curve leaving
// the corner (first) to the one arriving at it (last).
struct CornerStar {
  std::vector<CurveId> curves;
  std::vector<PatchId> patches;
  bool on_boundary = false;
};

CornerStar corner_star(const PatchLayout& l, CornerId c) {
  // In each patch at c, the side leaving c follows (turning round c) the side arriving at c.
  CornerStar star;
  std::map<CurveId, CurveId> next;
  std::vector<CurveId> arriving;
  for (std::size_t pi = 0; pi < l.patches().size(); ++pi) {
    const Patch& p = l.patches()[pi];
    if (!p.alive) continue;
    const std::size_t n = p.sides.size();
    for (std::size_t i = 0; i < n; ++i) {
      if (l.side_start(p.sides[i]) != c) continue;
      next[p.sides[i].curve] = p.sides[(i + n - 1) % n].curve;
      arriving.push_back(p.sides[(i + n - 1) % n].curve);
      star.patches.push_back(PatchId(pi));
    }
  }
  std::vector<CurveId> at_corner;
  for (std::size_t k = 0; k < l.curves().size(); ++k) {
    const Curve& curve = l.curves()[k];
    if (!curve.alive || (curve.start != c && curve.end != c)) continue;
    at_corner.push_back(CurveId(k));
    star.on_boundary = star.on_boundary || curve.on_mesh_boundary();
  }
  if (at_corner.empty()) throw TopologyError("corner " + str(c) + " is the end of no curve");
  CurveId first = at_corner.front();
  if (star.on_boundary) {
    const auto leaving = std::find_if(at_corner.begin(), at_corner.end(), [&](CurveId k) {
      return std::find(arriving.begin(), arriving.end(), k) == arriving.end();
    });
    if (leaving == at_corner.end()) throw TopologyError("corner " + str(c) + ": no boundary curve leaves it");
    first = *leaving;
  }
  for (CurveId k = first;;) {
    star.curves.push_back(k);
    const auto it = next.find(k);
    if (it == next.end() || it->second == first || star.curves.size() > at_corner.size()) break;
    k = it->second;
  }
  if (star.curves.size() != at_corner.size())
    throw TopologyError("corner " + str(c) + ": its " + str(at_corner.size()) + " curves do not go round it in one " +
                        (star.on_boundary ? "fan" : "cycle") + " of patches");
  return star;
}

CornerId far_end(const Curve& k, CornerId c) { return k.start == c ? k.end : k.start; }

// A boundary corner slides along its two boundary curves, joined into one chain (from the far end
// of the arriving curve to the far end of the leaving one) and split again at a vertex of it.
std::vector<SurfacePoint> boundary_chain(const PatchLayout& l, CornerId c, const CornerStar& star) {
  const Curve &out = l.curve(star.curves.front()), &in = l.curve(star.curves.back());
  if (!out.on_mesh_boundary() || !in.on_mesh_boundary() || out.start != c || in.end != c)
    throw TopologyError("corner " + str(c) + " is on the mesh boundary but not between two boundary curves");
  std::vector<SurfacePoint> chain = in.path;
  detail::append_path(l.base(), chain, out.path);
  return chain;
}

void split_chain(PatchLayout& l, const CornerStar& star, const std::vector<SurfacePoint>& chain, std::size_t at) {
  l.set_path(star.curves.back(), std::vector<SurfacePoint>(chain.begin(), chain.begin() + static_cast<std::ptrdiff_t>(at) + 1));
  l.set_path(star.curves.front(), std::vector<SurfacePoint>(chain.begin() + static_cast<std::ptrdiff_t>(at), chain.end()));
}

// The paper's rule (Fig. 4): every interior curve at c is the section of the plane described in
// the header, walked inside the corner's patches.
void route_on_fig4_planes(PatchLayout& l, CornerId c, const CornerStar& star, const std::vector<char>& allowed) {
  const SurfaceMesh& mesh = l.base();
  const SurfacePoint a = corner_point(l, c);
  const Vec3 pa = a.position(mesh);
  const std::size_t d = star.curves.size();
  const bool even = !star.on_boundary && d % 2 == 0;
  for (std::size_t i = 0; i < d; ++i) {
    const Curve& k = l.curve(star.curves[i]);
    if (k.on_mesh_boundary()) continue;
    const CornerId b = far_end(k, c);
    const Vec3 pb = corner_point(l, b).position(mesh);
    std::vector<CandidatePlane> planes;
    if (even) {
      const CornerId opposite = far_end(l.curve(star.curves[(i + d / 2) % d]), c);
      planes.push_back({plane_through(pa, pb, corner_point(l, opposite).position(mesh)),
                        "the plane through the new position and corners " + str(b) + " and " + str(opposite)});
    } else if (const auto mid = detail::closest_on_faces(mesh, allowed, 0.5 * (pa + pb))) {
      planes.push_back({plane_through(pa, pb, *mid), "the plane through the new position, corner " + str(b) +
                                                         " and the projection of their midpoint " + detail::format_position(*mid)});
    }
    planes.push_back({detail::normal_section(mesh, a, corner_point(l, b)), "the normal section through the new position and corner " + str(b)});
    l.set_path(star.curves[i], detail::route_on_planes(mesh, corner_point(l, k.start), corner_point(l, k.end), planes, allowed,
                                                       "curve " + str(star.curves[i])));
  }
}

// The local modification (§2.4): every interior curve at c runs from the corner's new point a
// along the shortest path of mesh edges inside the corner's patches to where it joins its old path
// near its far end (the old path on from there), keeping off the curves routed before it and off
// the old paths' kept parts; the one of curve `first` is routed first. A curve whose old path
// passes through a keeps its part from a on.
void route_shortest(PatchLayout& l, CornerId c, const CornerStar& star, const std::vector<std::vector<SurfacePoint>>& old_paths,
                    const std::vector<char>& inside, detail::Barriers barriers, std::size_t first) {
  const SurfaceMesh& mesh = l.base();
  const SurfacePoint a = corner_point(l, c);
  const std::size_t d = star.curves.size();
  // Per curve, its old path from c to its far end, and where the new route joins it.
  std::vector<std::vector<SurfacePoint>> old(d);
  std::vector<detail::Joint> joint(d);
  auto no_path = [&](std::size_t i) {
    const CornerId b = far_end(l.curve(star.curves[i]), c);
    return TopologyError("curve " + str(star.curves[i]) + ": no path inside the patches reaches corner " + str(b) + " at " +
                         detail::point_text(mesh, corner_point(l, b)));
  };
  for (std::size_t i = 0; i < d; ++i) {
    const Curve& k = l.curve(star.curves[i]);
    if (k.on_mesh_boundary()) continue;
    old[i] = old_paths[i];
    if (k.start != c) std::reverse(old[i].begin(), old[i].end());
    const auto on = std::find_if(old[i].begin(), old[i].end(), [&](const SurfacePoint& q) { return same_point(mesh, q, a); });
    if (on != old[i].end()) {
      joint[i] = {static_cast<std::size_t>(on - old[i].begin()), a.vertex};
    } else if (const auto j = detail::joining_point(mesh, old[i], inside, barriers)) {
      joint[i] = *j;
    } else {
      throw no_path(i);
    }
  }
  for (std::size_t i = 0; i < d; ++i) {
    if (old[i].empty()) continue;
    detail::bar_points(mesh, std::span(old[i]).subspan(joint[i].index), barriers);
    barriers.vertex[joint[i].via.index()] = 1;
  }
  for (std::size_t j = 0; j < d; ++j) {
    const std::size_t i = (first + j) % d;
    const Curve& k = l.curve(star.curves[i]);
    if (k.on_mesh_boundary()) continue;
    std::vector<SurfacePoint> path = detail::shortest_inside(mesh, a, SurfacePoint::at_vertex(joint[i].via), barriers);
    if (path.empty()) throw no_path(i);
    detail::append_path(mesh, path, std::vector<SurfacePoint>(old[i].begin() + static_cast<std::ptrdiff_t>(joint[i].index), old[i].end()));
    if (k.start != c) std::reverse(path.begin(), path.end());
    l.set_path(star.curves[i], std::move(path));
  }
}

// Everything a move needs, computed once from the layout before it.
struct MovePlan {
  CornerStar star;
  std::vector<char> allowed;  // base faces of the corner's patches
  detail::Barriers barriers;  // of every curve but the corner's interior ones
  std::vector<char> inside;   // base vertices the corner may go to (interior corners)
  std::vector<SurfacePoint> chain;  // the joined boundary curves (boundary corners)
  std::vector<std::vector<SurfacePoint>> old_paths;  // per curve of the star, its path before the move
};

// Corner c put at vertex v, its curves routed by the planes (attempt 0) or by shortest paths, the
// one of curve (attempt - 1) first (a path found first may wall off another's way).
void place(PatchLayout& l, CornerId c, const MovePlan& plan, Vertex v, std::size_t attempt) {
  const SurfaceMesh& mesh = l.base();
  if (plan.star.on_boundary) {
    const auto it = std::find_if(plan.chain.begin() + 1, plan.chain.end() - 1,
                                 [&](const SurfacePoint& q) { return q.is_vertex() && q.vertex == v; });
    split_chain(l, plan.star, plan.chain, static_cast<std::size_t>(it - plan.chain.begin()));
  }
  const SurfacePoint a = SurfacePoint::at_vertex(v);
  for (std::size_t other = 0; other < l.corners().size(); ++other)
    if (l.corners()[other].alive && CornerId(other) != c && same_point(mesh, corner_point(l, CornerId(other)), a))
      throw TopologyError("the new position " + detail::point_text(mesh, a) + " is where corner " + str(other) + " is");
  detail::set_corner_point(l, c, a);
  if (attempt > 0)
    route_shortest(l, c, plan.star, plan.old_paths, plan.inside, plan.barriers, attempt - 1);
  else
    route_on_fig4_planes(l, c, plan.star, plan.allowed);
}

// The layout with c at v, or the reason it cannot be (the paper's planes, then shortest paths).
std::optional<PatchLayout> try_place(const PatchLayout& layout, CornerId c, const MovePlan& plan, Vertex v, std::string& why) {
  for (std::size_t attempt = 0; attempt <= plan.star.curves.size(); ++attempt) {
    PatchLayout copy = layout;
    try {
      apply_edit(copy, op, [&](PatchLayout& l) { place(l, c, plan, v, attempt); });
      return copy;
    } catch (const EditRefused& e) {
      if (attempt == 0) why = e.what();
    }
  }
  return std::nullopt;
}

// The plan of a move of c.
// \throw TopologyError when the corner's curves and patches do not go round it as a layout's do.
MovePlan plan_move(const PatchLayout& layout, CornerId c) {
  MovePlan plan;
  plan.star = corner_star(layout, c);
  const CutLayout cut = layout.cut();
  plan.allowed = detail::base_faces_of(layout, cut, plan.star.patches);
  std::vector<CurveId> interior;
  for (const CurveId k : plan.star.curves)
    if (!layout.curve(k).on_mesh_boundary()) interior.push_back(k);
  plan.barriers = detail::barriers_of(layout, interior);
  for (const CurveId k : plan.star.curves) plan.old_paths.push_back(layout.curve(k).path);
  plan.inside = detail::vertices_inside(layout, cut, plan.star.patches, plan.barriers);
  if (plan.star.on_boundary) plan.chain = boundary_chain(layout, c, plan.star);
  return plan;
}

// A refusal of the move in the user's terms, with the place its reason names.
EditRefused refusal(const std::string& request, const detail::UserReason& reason) {
  return EditRefused(std::string(op) + ": " + request + ": " + reason.text, reason.place);
}

}  // namespace

CornerMoveRegion corner_move_region(const PatchLayout& layout, CornerId c) {
  live_corner(layout, c, op);
  MovePlan plan;
  try {
    plan = plan_move(layout, c);
  } catch (const TopologyError& e) {
    throw EditRefused(std::string(op) + ": " + e.what());
  }
  CornerMoveRegion region;
  region.on_boundary = plan.star.on_boundary;
  if (plan.star.on_boundary) {
    for (std::size_t i = 1; i + 1 < plan.chain.size(); ++i)
      if (plan.chain[i].is_vertex()) region.vertices.push_back(plan.chain[i].vertex);
    std::sort(region.vertices.begin(), region.vertices.end(), [](Vertex a, Vertex b) { return a.index() < b.index(); });
    region.vertices.erase(std::unique(region.vertices.begin(), region.vertices.end()), region.vertices.end());
  } else {
    for (std::size_t v = 0; v < plan.inside.size(); ++v)
      if (plan.inside[v]) region.vertices.push_back(Vertex(v));
  }
  return region;
}

CornerMove move_corner(PatchLayout& layout, CornerId c, const Vec3& to) {
  live_corner(layout, c, op);
  const SurfaceMesh& mesh = layout.base();
  const detail::MeshTarget target = detail::snap_to_mesh(mesh, to, std::string(op) + ": the new position of corner " + str(c));
  MovePlan plan;
  std::vector<Vertex> way;  // from the corner's place (excluded) to the goal
  std::string goal_problem;
  try {
    plan = plan_move(layout, c);
    if (plan.star.on_boundary) {
      // Along the boundary, to the chain's vertex nearest the request.
      const std::size_t here = plan.star.curves.size() ? layout.curve(plan.star.curves.back()).path.size() - 1 : 0;
      std::size_t best = 0;
      for (std::size_t i = 1; i + 1 < plan.chain.size(); ++i)
        if (plan.chain[i].is_vertex() && (best == 0 || (plan.chain[i].position(mesh) - target.closest).squaredNorm() <
                                                           (plan.chain[best].position(mesh) - target.closest).squaredNorm()))
          best = i;
      if (best == 0) throw TopologyError("corner " + str(c) + ": its boundary curves have no vertex to move it to");
      for (std::size_t i = here; i != best;) {
        i = best > here ? i + 1 : i - 1;
        if (plan.chain[i].is_vertex()) way.push_back(plan.chain[i].vertex);
      }
      if (best == here && plan.chain[here].is_vertex()) way.push_back(plan.chain[here].vertex);
    } else {
      // Inside the corner's patches, along the shortest way there; a request outside them goes to
      // the point of them nearest to it.
      Vertex goal = target.vertex;
      if (!plan.inside[goal.index()]) {
        for (std::size_t other = 0; other < layout.corners().size(); ++other)
          if (layout.corners()[other].alive && CornerId(other) != c &&
              same_point(mesh, corner_point(layout, CornerId(other)), SurfacePoint::at_vertex(goal)))
            goal_problem = "the new position " + detail::format_position(mesh.position(goal)) + " is where corner " + str(other) + " is";
        if (goal_problem.empty())
          goal_problem = mesh.is_boundary(goal) ? "corner " + str(c) + " is inside the mesh and cannot move onto the mesh boundary (at " +
                                                    detail::format_position(mesh.position(goal)) + ")"
                                              : "the new position " + detail::format_position(mesh.position(goal)) +
                                                    " is outside the patches around corner " + str(c);
        goal = Vertex();
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t v = 0; v < mesh.n_vertices(); ++v)
          if (plan.inside[v])
            if (const double d = (mesh.position(Vertex(v)) - target.closest).squaredNorm(); d < best) best = d, goal = Vertex(v);
      }
      const SurfacePoint here = corner_point(layout, c);
      if (goal.valid() && here.is_vertex() && here.vertex == goal) {
        // Asked to stay: its curves are routed again. The nearest allowed point being its own
        // place is no move: refused below, the way empty.
        if (goal_problem.empty()) way.push_back(goal);
      } else if (goal.valid()) {
        detail::Barriers bars = plan.barriers;
        for (const SurfacePoint& q : detail::shortest_inside(mesh, here, SurfacePoint::at_vertex(goal), bars))
          if (q.is_vertex() && !(here.is_vertex() && q.vertex == here.vertex)) way.push_back(q.vertex);
      }
    }
  } catch (const EditRefused&) {
    throw;
  } catch (const TopologyError& e) {
    throw EditRefused(std::string(op) + ": " + e.what());
  }
  const std::string request = "corner " + str(c) + " cannot move to " + detail::format_position(target.closest);
  if (way.empty()) throw refusal(request, detail::user_refusal(mesh, goal_problem));

  // The goal first; when refused, the last point of the way that is allowed, by bisection.
  std::string why_goal, why;
  std::optional<PatchLayout> landed = try_place(layout, c, plan, way.back(), why_goal);
  std::size_t at = way.size() - 1;
  if (!landed) {
    std::ptrdiff_t lo = -1, hi = static_cast<std::ptrdiff_t>(way.size()) - 1;
    std::string why_step = why_goal;
    while (hi - lo > 1) {
      const std::ptrdiff_t mid = (lo + hi) / 2;
      if (auto l = try_place(layout, c, plan, way[static_cast<std::size_t>(mid)], why)) {
        landed = std::move(l);
        lo = mid;
      } else {
        why_step = why;
        hi = mid;
      }
    }
    if (!landed) {
      detail::UserReason reason = detail::user_refusal(mesh, goal_problem.empty() ? why_goal : goal_problem);
      const detail::UserReason step = detail::user_refusal(mesh, why_step);
      if (step.text != reason.text) reason.text += "; and it cannot move any way there: " + step.text;
      if (!reason.place) reason.place = step.place;
      throw refusal(request, reason);
    }
    at = static_cast<std::size_t>(lo);
  }
  CornerMove result;
  result.landed = SurfacePoint::at_vertex(way[at]);
  result.exact = at + 1 == way.size() && goal_problem.empty();
  if (!result.exact) result.why_not_exact = detail::user_reason(mesh, !goal_problem.empty() ? goal_problem : why_goal);
  layout = std::move(*landed);
  return result;
}

}  // namespace meshfit

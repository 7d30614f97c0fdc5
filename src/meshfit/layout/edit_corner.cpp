#include "meshfit/layout/edit_corner.h"

#include <algorithm>
#include <map>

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

// A boundary corner slides along its two boundary curves: they are joined into one chain and split
// again at the chain's vertex nearest the target.
SurfacePoint slide_along_boundary(PatchLayout& l, CornerId c, const CornerStar& star, const Vec3& target) {
  const CurveId leaving = star.curves.front(), arriving = star.curves.back();
  const Curve &out = l.curve(leaving), &in = l.curve(arriving);
  if (!out.on_mesh_boundary() || !in.on_mesh_boundary() || out.start != c || in.end != c)
    throw TopologyError("corner " + str(c) + " is on the mesh boundary but not between two boundary curves");
  const SurfaceMesh& mesh = l.base();
  std::vector<SurfacePoint> chain = in.path;
  detail::append_path(mesh, chain, out.path);
  std::size_t best = 0;
  for (std::size_t i = 1; i + 1 < chain.size(); ++i)
    if (chain[i].is_vertex() && (best == 0 || (chain[i].position(mesh) - target).squaredNorm() <
                                                  (chain[best].position(mesh) - target).squaredNorm()))
      best = i;
  if (best == 0) throw TopologyError("corner " + str(c) + ": its boundary curves have no vertex to move it to");
  l.set_path(arriving, std::vector<SurfacePoint>(chain.begin(), chain.begin() + static_cast<std::ptrdiff_t>(best) + 1));
  l.set_path(leaving, std::vector<SurfacePoint>(chain.begin() + static_cast<std::ptrdiff_t>(best), chain.end()));
  return chain[best];
}

SurfacePoint move_inside(const PatchLayout& l, CornerId c, const detail::MeshTarget& target, const std::vector<char>& allowed) {
  const SurfaceMesh& mesh = l.base();
  const Vertex v = target.vertex;
  if (mesh.is_boundary(v))
    throw TopologyError("corner " + str(c) + " is inside the mesh and cannot move onto the mesh boundary (vertex " + str(v) + " at " +
                        detail::format_position(mesh.position(v)) + ")");
  bool inside = false;
  mesh.for_each_outgoing(v, [&](Halfedge h) { inside = inside || allowed[mesh.face(h).index()]; });
  if (!inside)
    throw TopologyError("the new position " + detail::format_position(mesh.position(v)) + " (vertex " + str(v) +
                        ") is outside the patches around corner " + str(c));
  return SurfacePoint::at_vertex(v);
}

}  // namespace

void move_corner(PatchLayout& layout, CornerId c, const Vec3& to) {
  live_corner(layout, c, op);
  const SurfaceMesh& mesh = layout.base();
  const detail::MeshTarget target = detail::snap_to_mesh(mesh, to, std::string(op) + ": the new position of corner " + str(c));
  apply_edit(layout, op, [&](PatchLayout& l) {
    const CornerStar star = corner_star(l, c);
    const CutLayout cut = l.cut();
    const std::vector<char> allowed = detail::base_faces_of(l, cut, star.patches);
    const SurfacePoint a = star.on_boundary ? slide_along_boundary(l, c, star, target.closest) : move_inside(l, c, target, allowed);
    for (std::size_t other = 0; other < l.corners().size(); ++other)
      if (l.corners()[other].alive && CornerId(other) != c && same_point(mesh, corner_point(l, CornerId(other)), a))
        throw TopologyError("the new position " + detail::point_text(mesh, a) + " is where corner " + str(other) + " is");
    detail::set_corner_point(l, c, a);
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
  });
}

}  // namespace meshfit

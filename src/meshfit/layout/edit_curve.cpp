#include "meshfit/layout/edit_curve.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "meshfit/layout/detail/curve_cut.h"
#include "meshfit/layout/detail/edit_routing.h"
#include "meshfit/layout/plane_walk.h"

namespace meshfit {
namespace {

using detail::CandidatePlane;
using detail::corner_point;
using detail::point_text;

std::string str(std::size_t i) { return std::to_string(i); }
std::string str(CurveId k) { return std::to_string(k.value()); }

void refuse_on_boundary(const Curve& c, CurveId k) {
  if (c.on_mesh_boundary()) throw TopologyError("curve " + str(k) + " lies on the mesh boundary, which it must follow");
}

// The base faces of the curve's two patches, where its new route may run.
std::vector<char> faces_beside(const PatchLayout& l, const Curve& c) {
  const PatchId sides[] = {c.left, c.right};
  return detail::base_faces_of(l, l.cut(), sides);
}

// The point of `path[first..last]` halfway along it by length.
Vec3 middle_of(const SurfaceMesh& mesh, const std::vector<SurfacePoint>& path, std::size_t first, std::size_t last) {
  double total = 0;
  for (std::size_t i = first; i < last; ++i) total += (path[i + 1].position(mesh) - path[i].position(mesh)).norm();
  double run = 0;
  for (std::size_t i = first; i < last; ++i) {
    const Vec3 p = path[i].position(mesh), q = path[i + 1].position(mesh);
    const double l = (q - p).norm();
    if (run + l >= total / 2 && l > 0) return p + (total / 2 - run) / l * (q - p);
    run += l;
  }
  return path[last].position(mesh);
}

}  // namespace

CurveReroute reroute_curve(PatchLayout& layout, CurveId k, const Vec3& through) {
  constexpr const char* op = "reroute_curve";
  live_curve(layout, k, op);
  const SurfaceMesh& mesh = layout.base();
  const detail::MeshTarget target =
      detail::snap_to_mesh(mesh, through, std::string(op) + ": the point curve " + str(k) + " is to pass through");
  CurveReroute result;
  // A point outside the curve's two patches is replaced by their vertex nearest to it.
  Vertex goal = target.vertex;
  if (const Curve& c = layout.curve(k); !c.on_mesh_boundary()) {
    for (const CornerId end : {c.start, c.end})
      if (same_point(mesh, corner_point(layout, end), SurfacePoint::at_vertex(goal)))
        throw EditRefused(std::string(op) + ": the point " + detail::format_position(mesh.position(goal)) + " (vertex " +
                          std::to_string(goal.value()) + ") is an end of curve " + str(k),
                          mesh.position(goal));
    const CurveId self[] = {k};
    const PatchId sides[] = {c.left, c.right};
    const std::vector<char> inside = detail::vertices_inside(layout, layout.cut(), sides, detail::barriers_of(layout, self));
    if (!inside[goal.index()]) {
      result.why_not_exact = "the curve cannot leave its two patches (" + detail::format_position(mesh.position(goal)) + " is outside them)";
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t v = 0; v < mesh.n_vertices(); ++v)
        if (inside[v])
          if (const double d = (mesh.position(Vertex(v)) - target.closest).squaredNorm(); d < best) best = d, goal = Vertex(v);
    }
  }
  const SurfacePoint p = SurfacePoint::at_vertex(goal);
  result.through = p;
  result.exact = goal == target.vertex;
  // The paper's plane for both halves; where it does not cut the surface (flat regions), each
  // half's own normal section.
  auto on_planes = [&](PatchLayout& l) {
    const Curve& c = l.curve(k);
    refuse_on_boundary(c, k);
    const SurfacePoint a = corner_point(l, c.start), b = corner_point(l, c.end);
    if (same_point(mesh, a, p) || same_point(mesh, b, p))
      throw TopologyError("the point " + point_text(mesh, p) + " (vertex " + std::to_string(target.vertex.value()) +
                          ") is an end of curve " + str(k));
    const std::vector<char> allowed = faces_beside(l, c);
    const CandidatePlane plane{plane_through(a.position(mesh), b.position(mesh), p.position(mesh)),
                               "the plane through its ends and " + point_text(mesh, p)};
    auto half = [&](const SurfacePoint& x, const SurfacePoint& y, const char* which) {
      return detail::route_on_planes(mesh, x, y, {plane, {detail::normal_section(mesh, x, y), "the normal section through " + std::string(which)}},
                                     allowed, "curve " + str(k) + ", " + which);
    };
    std::vector<SurfacePoint> path = half(a, p, "its start and the point");
    if (std::any_of(path.begin(), path.end(), [&](const SurfacePoint& q) { return same_point(mesh, q, b); }))
      throw TopologyError("curve " + str(k) + ": the plane reaches the curve's end before the point " + point_text(mesh, p));
    detail::append_path(mesh, path, half(p, b, "the point and its end"));
    l.set_path(k, std::move(path));
  };
  // The local modification (§2.4): shortest edge paths inside the two patches from near the start
  // to the point and on to near the end, joining the old path where it leaves and enters its ends.
  auto shortest = [&](PatchLayout& l) {
    const Curve& c = l.curve(k);
    const CurveId self[] = {k};
    const PatchId sides[] = {c.left, c.right};
    detail::Barriers barriers = detail::barriers_of(l, self);
    const std::vector<char> inside = detail::vertices_inside(l, l.cut(), sides, barriers);
    if (!inside[p.vertex.index()])
      throw TopologyError("the point " + point_text(mesh, p) + " is outside the patches beside curve " + str(k));
    std::vector<SurfacePoint> backward(c.path.rbegin(), c.path.rend());
    const auto to_end = detail::joining_point(mesh, c.path, inside, barriers);
    const auto to_start = detail::joining_point(mesh, backward, inside, barriers);
    if (!to_end || !to_start || c.path.size() - 1 - to_start->index > to_end->index)
      throw TopologyError("curve " + str(k) + ": no path inside the patches reaches its ends");
    const std::size_t start_part = c.path.size() - 1 - to_start->index;  // the old path is kept up to here
    detail::bar_points(mesh, std::span(c.path).first(start_part + 1), barriers);
    detail::bar_points(mesh, std::span(c.path).subspan(to_end->index), barriers);
    barriers.vertex[to_end->via.index()] = 1;
    std::vector<SurfacePoint> path(c.path.begin(), c.path.begin() + static_cast<std::ptrdiff_t>(start_part) + 1);
    for (const auto& [from, to] : {std::pair{to_start->via, p.vertex}, std::pair{p.vertex, to_end->via}}) {
      const std::vector<SurfacePoint> piece = detail::shortest_inside(mesh, SurfacePoint::at_vertex(from), SurfacePoint::at_vertex(to), barriers);
      if (piece.empty()) throw TopologyError("curve " + str(k) + ": no path inside the patches reaches the point " + point_text(mesh, p));
      detail::append_path(mesh, path, piece);
    }
    detail::append_path(mesh, path, std::vector<SurfacePoint>(c.path.begin() + static_cast<std::ptrdiff_t>(to_end->index), c.path.end()));
    l.set_path(k, std::move(path));
  };
  std::string why;
  for (const bool fallback : {false, true}) {
    try {
      if (fallback)
        apply_edit(layout, op, shortest);
      else
        apply_edit(layout, op, on_planes);
      return result;
    } catch (const EditRefused& e) {
      if (!fallback) why = e.what();
      // A refusal the fallback cannot help with (the curve, the point) is said as it is.
      if (std::string(e.what()).find("mesh boundary") != std::string::npos || std::string(e.what()).find("is an end of") != std::string::npos)
        throw;
      if (fallback && std::string(e.what()).find("outside the patches") != std::string::npos) why = e.what();
    }
  }
  const detail::UserReason reason = detail::user_refusal(mesh, why);
  throw EditRefused(std::string(op) + ": curve " + str(k) + " cannot pass through " + point_text(mesh, p) + ": " + reason.text, reason.place);
}

void replace_segment(PatchLayout& layout, CurveId k, const Vec3& from, const Vec3& to, const std::vector<Vec3>& via) {
  constexpr const char* op = "replace_segment";
  const Curve& curve = live_curve(layout, k, op);
  const SurfaceMesh& mesh = layout.base();
  auto nearest = [&](const Vec3& q) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < curve.path.size(); ++i)
      if ((curve.path[i].position(mesh) - q).squaredNorm() < (curve.path[best].position(mesh) - q).squaredNorm()) best = i;
    return best;
  };
  std::size_t first = nearest(from), last = nearest(to);
  if (first == last)
    throw InvalidInputError(std::string(op) + ": the segment's ends " + detail::format_position(from) + " and " +
                            detail::format_position(to) + " land on the same point " + point_text(mesh, curve.path[first]) +
                            " of curve " + str(k));
  std::vector<SurfacePoint> through;
  for (std::size_t i = 0; i < via.size(); ++i)
    through.push_back(SurfacePoint::at_vertex(
        detail::snap_to_mesh(mesh, via[i], std::string(op) + ": via point " + str(i) + " of curve " + str(k)).vertex));
  if (first > last) {
    std::swap(first, last);
    std::reverse(through.begin(), through.end());
  }
  apply_edit(layout, op, [&](PatchLayout& l) {
    const Curve& c = l.curve(k);
    refuse_on_boundary(c, k);
    const std::vector<char> allowed = faces_beside(l, c);
    std::vector<SurfacePoint> stops = {c.path[first]};
    detail::append_path(mesh, stops, through);
    detail::append_path(mesh, stops, {c.path[last]});
    std::vector<SurfacePoint> path(c.path.begin(), c.path.begin() + static_cast<std::ptrdiff_t>(first));
    for (std::size_t i = 0; i + 1 < stops.size(); ++i) {
      const SurfacePoint &a = stops[i], &b = stops[i + 1];
      std::vector<CandidatePlane> planes;
      if (through.empty()) {
        const Vec3 middle = middle_of(mesh, c.path, first, last);
        planes.push_back({plane_through(a.position(mesh), b.position(mesh), middle),
                          "the plane through the segment's ends and its old middle " + detail::format_position(middle)});
      }
      planes.push_back({detail::normal_section(mesh, a, b), "the normal section through the piece's ends"});
      detail::append_path(mesh, path, detail::route_on_planes(mesh, a, b, planes, allowed,
                                                        "curve " + str(k) + ", new segment piece " + str(i)));
    }
    detail::append_path(mesh, path, std::vector<SurfacePoint>(c.path.begin() + static_cast<std::ptrdiff_t>(last), c.path.end()));
    l.set_path(k, std::move(path));
  });
}

}  // namespace meshfit

#include "meshfit/layout/split_patch.h"

#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "meshfit/layout/detail/curve_cut.h"
#include "meshfit/layout/detail/patch_surgery.h"
#include "meshfit/layout/cut_mesh.h"

namespace meshfit {
namespace {

constexpr const char* op = "split";

// Where a point lies on a patch's boundary: at the start corner of side `side`, or at point `index`
// inside its curve's path. Positions around the boundary: corner i is 2i, the inside of side i 2i + 1.
struct Place {
  std::size_t side = 0;
  bool at_corner = true;
  std::size_t index = 0;
  std::size_t position() const { return 2 * side + (at_corner ? 0 : 1); }
};

std::optional<Place> locate(const PatchLayout& l, PatchId p, const SurfacePoint& x) {
  const SurfaceMesh& m = l.base();
  const auto& sides = l.patch(p).sides;
  for (std::size_t i = 0; i < sides.size(); ++i)
    if (same_point(m, l.corner(l.side_start(sides[i])).point, x)) return Place{i, true, 0};
  for (std::size_t i = 0; i < sides.size(); ++i) {
    const auto& path = l.curve(sides[i].curve).path;
    for (std::size_t j = 1; j + 1 < path.size(); ++j)
      if (same_point(m, path[j], x)) return Place{i, false, j};
  }
  return std::nullopt;
}

std::string describe(const SurfaceMesh& m, const SurfacePoint& x) { return detail::format_position(x.position(m)); }

// The corner at x on p's boundary, splitting the curve x lies inside (recorded in `result`).
CornerId corner_at(PatchLayout& l, PatchId p, const SurfacePoint& x, SplitResult& result) {
  const SurfaceMesh& m = l.base();
  const auto place = locate(l, p, x);
  const auto& sides = l.patch(p).sides;
  if (place->at_corner) return l.side_start(sides[place->side]);
  // Judged as the cut will see it: the path snapped, its ends kept.
  const CurveId k = sides[place->side].curve;
  const Curve& c = l.curve(k);
  std::vector<SurfacePoint> snapped = snap_path(m, c.path, CutOptions{}.snap_fraction);
  if (snapped.size() < 2) throw TopologyError("curve " + std::to_string(k.value()) + " collapses when cut");
  snapped.front() = c.path.front();
  snapped.back() = c.path.back();
  const SurfacePoint xs = snap_point(m, x, CutOptions{}.snap_fraction);
  std::size_t index = 0;
  for (std::size_t j = 1; j + 1 < snapped.size(); ++j)
    if (same_point(m, snapped[j], xs)) index = j;
  if (index == 0)
    throw TopologyError("the point " + describe(m, x) + " is too close to an end of curve " + std::to_string(k.value()) +
                        " to become a corner");
  l.set_path(k, std::move(snapped));
  const CurveSplit split = l.split_curve(k, index);
  result.new_corners.push_back(split.corner);
  result.split_curves.push_back(k);
  result.split_off.push_back(split.second);
  return split.corner;
}

}  // namespace

SplitResult split_patch(PatchLayout& layout, PatchId p, const SurfacePoint& a, const SurfacePoint& b, const SplitOptions& options) {
  live_patch(layout, p, op);
  const SurfaceMesh& m = layout.base();
  const auto pa = locate(layout, p, a), pb = locate(layout, p, b);
  for (const auto& [place, x, name] : {std::tuple{pa, a, "a"}, std::tuple{pb, b, "b"}})
    if (!place)
      throw InvalidInputError(std::string(op) + ": point " + name + " at " + describe(m, x) + " is neither a corner of patch " +
                              std::to_string(p.value()) + " nor a point of its sides' paths");
  // Sides touching each place: corner i touches sides i - 1 and i, the inside of side i only side i.
  const std::size_t n = layout.patch(p).sides.size();
  auto touches = [&](const Place& x, std::size_t side) {
    return x.side == side || (x.at_corner && (x.side + n - 1) % n == side);
  };
  for (std::size_t s = 0; s < n; ++s)
    if (touches(*pa, s) && touches(*pb, s))
      throw EditRefused(std::string(op) + ": points a and b both lie on side " + std::to_string(s) + " (curve " +
                        std::to_string(layout.patch(p).sides[s].curve.value()) + ") of patch " + std::to_string(p.value()) +
                        "; a split curve must join two different sides");
  SplitResult result;
  apply_edit(layout, op, [&](PatchLayout& l) {
    result = SplitResult{};
    const CornerId ca = corner_at(l, p, a, result);
    const CornerId cb = corner_at(l, p, b, result);
    const CutLayout cut = l.cut();
    detail::PatchRouter router(l, cut);
    if (!router.embed(p)) throw TopologyError("patch " + std::to_string(p.value()) + " is not a disk with one boundary loop");
    const SurfacePoint &xa = l.corner(ca).point, &xb = l.corner(cb).point;
    const Vertex va = router.cut_vertex(xa), vb = router.cut_vertex(xb);
    std::vector<SurfacePoint> path = router.route(va, SurfacePoint::at_vertex(vb), xa, xb);
    if (path.empty())
      throw TopologyError("no route from " + describe(m, xa) + " to " + describe(m, xb) + " inside patch " + std::to_string(p.value()));
    if (options.smooth)
      if (std::vector<SurfacePoint> smooth = router.smoothed(va, vb, path, options.max_length_ratio); !smooth.empty()) {
        path = std::move(smooth);
        result.smoothed = true;
      }
    const auto [added, curve] = detail::split_patch_along(l, p, ca, cb, std::move(path));
    result.kept = p;
    result.added = added;
    result.curve = curve;
  });
  return result;
}

BoundarySnap snap_to_patch_boundary(const PatchLayout& layout, PatchId p, const Vec3& x, double max_distance) {
  const Patch& patch = live_patch(layout, p, op);
  const SurfaceMesh& m = layout.base();
  BoundarySnap best;
  best.distance = std::numeric_limits<double>::infinity();
  auto consider = [&](const SurfacePoint& s) {
    const double d = (s.position(m) - x).norm();
    if (d < best.distance) best = {s, d};
  };
  for (const PatchSide& s : patch.sides) {
    consider(layout.corner(layout.side_start(s)).point);
    const auto& path = layout.curve(s.curve).path;
    for (std::size_t j = 1; j + 1 < path.size(); ++j) consider(path[j]);
  }
  if (!(best.distance <= max_distance))
    throw InvalidInputError(std::string(op) + ": the position " + detail::format_position(x) + " is " + std::to_string(best.distance) +
                            " from the boundary of patch " + std::to_string(p.value()) + " (at most " + std::to_string(max_distance) +
                            " allowed)");
  return best;
}

SplitResult split_patch(PatchLayout& layout, PatchId p, const Vec3& a, const Vec3& b, const SplitOptions& options) {
  double tolerance = options.max_snap_distance;
  if (!(tolerance > 0)) {
    const SurfaceMesh& m = layout.base();
    double total = 0;
    for (std::size_t e = 0; e < m.n_edges(); ++e) {
      const Halfedge h = m.halfedge(Edge(e));
      total += (m.position(m.to_vertex(h)) - m.position(m.from_vertex(h))).norm();
    }
    tolerance = 2 * total / static_cast<double>(std::max<std::size_t>(1, m.n_edges()));
  }
  const BoundarySnap sa = snap_to_patch_boundary(layout, p, a, tolerance), sb = snap_to_patch_boundary(layout, p, b, tolerance);
  SplitResult r = split_patch(layout, p, sa.point, sb.point, options);
  r.snap_distance_a = sa.distance;
  r.snap_distance_b = sb.distance;
  return r;
}

}  // namespace meshfit

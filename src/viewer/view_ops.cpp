#include "viewer/view_ops.h"

#include <limits>
#include <sstream>

#include "meshfit/mesh/mesh_hash.h"
#include "meshfit/segmentation/corners.h"

namespace meshfit::view {
namespace {

std::string number_text(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

ViewState add_corner(const ViewSession& session, const ViewState& state, const nlohmann::json& op) {
  const Vec3 at = op_point(op, "at");
  // Snapped on the input mesh: the refined mesh has the same surface, and the point is stored as
  // it will be given to `segment`, which snaps it again.
  const std::vector<SnappedCorner> snapped =
      snap_corners(session.input(), {CornerPoint{at, "add_corner"}}, session.options().tiles.snap);
  std::vector<Vec3> corners = state.user_corners;
  corners.push_back(snapped.front().closest);
  return session.segment(std::move(corners));
}

ViewState remove_corner(const ViewSession& session, const ViewState& state, const nlohmann::json& op) {
  const Vec3 at = op_point(op, "at");
  const double tolerance = snap_tolerance(session.input(), session.options().tiles.snap);
  std::size_t best = state.user_corners.size();
  double best_distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < state.user_corners.size(); ++i) {
    const double d = (state.user_corners[i] - at).norm();
    if (d < best_distance) best = i, best_distance = d;
  }
  if (best == state.user_corners.size() || best_distance > tolerance) {
    std::string message = "remove_corner: no user corner within " + number_text(tolerance) + " of " + point_text(at);
    double nearest = std::numeric_limits<double>::infinity();
    CornerId which;
    for (std::size_t c = 0; c < state.layout.corners.size(); ++c) {
      if (!state.layout.corners[c].alive) continue;
      const double d = (state.layout.corners[c].point.position(*state.mesh) - at).norm();
      if (d < nearest) nearest = d, which = CornerId(c);
    }
    if (which.valid() && nearest <= tolerance)
      message += ": corner " + std::to_string(which.value()) +
                 " was placed by the segmentation, not by the user, and would come back; move it instead";
    throw InvalidInputError(message);
  }
  std::vector<Vec3> corners = state.user_corners;
  corners.erase(corners.begin() + static_cast<std::ptrdiff_t>(best));
  return session.segment(std::move(corners));
}

}  // namespace

const std::map<std::string, ViewOp>& view_operations() {
  static const std::map<std::string, ViewOp> ops{{"add_corner", add_corner}, {"remove_corner", remove_corner}};
  return ops;
}

ViewState with_layout(const ViewState& state, PatchLayout layout) {
  ViewState next;
  next.user_corners = state.user_corners;
  next.mesh = layout.base_ptr();
  if (next.mesh == state.mesh) {
    next.tiles = state.tiles;
    next.corner_of_tile = state.corner_of_tile;
    next.refined_because = state.refined_because;
  }
  next.cut = layout.cut();
  validate_layout_or_throw(layout, &next.cut);
  next.layout = std::move(layout);
  next.mesh_hash = next.mesh == state.mesh ? state.mesh_hash : mesh_hash(*next.mesh);
  return next;
}

}  // namespace meshfit::view

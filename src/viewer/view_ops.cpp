#include "viewer/view_ops.h"

#include <algorithm>
#include <limits>

#include "meshfit/layout/edit_corner.h"
#include "meshfit/layout/edit_curve.h"
#include "meshfit/layout/edit_script.h"
#include "meshfit/layout/edit_user_corners.h"
#include "meshfit/mesh/mesh_hash.h"
#include "meshfit/segmentation/corners.h"

namespace meshfit::view {
namespace {

//! The op as the library's edit: parsed as a one-edit script, so the page's operations are exactly
//! the script format's (the same keys, the same checks).
//! \throw MalformedOp with the format's reason.
LayoutEdit parse_op(const nlohmann::json& op) {
  try {
    return parse_edit_script({{"format", edits_format}, {"edits", nlohmann::json::array({op})}}, "edit").edits.front();
  } catch (const InvalidInputError& e) {
    throw MalformedOp(e.what());
  }
}

//! `state` with its layout changed by `edit` (the library's own operation on a copy), keeping the
//! tiles. Used for the edits other than add_corner / remove_corner.
ViewState layout_edit(const ViewSession& session, const ViewState& state, const nlohmann::json& op) {
  const LayoutEdit edit = parse_op(op);
  PatchLayout layout = state.layout;
  apply_layout_edit(layout, edit, {.segment = session.options()});
  return with_layout(state, std::move(layout));
}

//! Where an edit put a point of the layout, for the state's `applied`.
nlohmann::json landing_json(const char* what, std::size_t id, const SurfaceMesh& mesh, const SurfacePoint& at, bool exact,
                            const std::string& why) {
  const Vec3 p = at.position(mesh);
  nlohmann::json j = {{what, id}, {"position", {p.x(), p.y(), p.z()}}, {"vertex", at.vertex.value()}, {"exact", exact}};
  if (!exact) j["why"] = why;
  return j;
}

//! move_corner and reroute_curve: the library's edit on a copy, keeping the tiles, and where it
//! put the corner or the curve.
ViewState landing_edit(const ViewSession&, const ViewState& state, const nlohmann::json& op) {
  const LayoutEdit edit = parse_op(op);
  PatchLayout layout = state.layout;
  nlohmann::json applied;
  if (const auto* move = std::get_if<MoveCornerEdit>(&edit)) {
    const CornerMove r = move_corner(layout, move->corner, move->to);
    applied = landing_json("corner", move->corner.value(), layout.base(), r.landed, r.exact, r.why_not_exact);
  } else {
    const auto& reroute = std::get<RerouteCurveEdit>(edit);
    const CurveReroute r = reroute_curve(layout, reroute.curve, reroute.through);
    applied = landing_json("curve", reroute.curve.value(), layout.base(), r.through, r.exact, r.why_not_exact);
  }
  ViewState next = with_layout(state, std::move(layout));
  next.applied = std::move(applied);
  return next;
}

//! The state of a new segmentation made by add_user_corner / remove_user_corner.
ViewState segmented_state(const ViewState& state, PatchLayout layout, SegmentedLayout segmented) {
  ViewState next;
  next.mesh = layout.base_ptr();
  next.tiles = std::move(segmented.tiled.tiles);
  next.corner_of_tile = std::move(segmented.rough.corner_of_tile);
  next.refined_because = state.refined_because;
  next.refined_because.insert(next.refined_because.end(), segmented.tiled.refined_because.begin(), segmented.tiled.refined_because.end());
  next.refined_because.insert(next.refined_because.end(), segmented.refined_because.begin(), segmented.refined_because.end());
  next.cut = layout.cut();
  validate_layout_or_throw(layout, &next.cut);
  next.layout = std::move(layout);
  next.mesh_hash = next.mesh == state.mesh ? state.mesh_hash : mesh_hash(*next.mesh);
  return next;
}

//! What adding or removing a user corner did, for the state's `applied`: the corner and the
//! patches taken and made, or that the whole mesh was segmented again and why.
nlohmann::json user_corner_json(const UserCornerEdit& r) {
  if (r.whole) return {{"whole", true}, {"why", r.why_whole}};
  auto ids = [](const std::vector<PatchId>& ps) {
    nlohmann::json a = nlohmann::json::array();
    for (PatchId p : ps) a.push_back(p.value());
    return a;
  };
  return {{"whole", false}, {"corner", r.corner.value()}, {"replaced", ids(r.replaced)}, {"rebuilt", ids(r.rebuilt)}};
}

//! The state after add_user_corner / remove_user_corner: a local edit keeps the tiles (those of
//! the last whole segmentation), a whole segmentation brings its own.
ViewState user_corner_state(const ViewState& state, PatchLayout layout, SegmentedLayout segmented, const UserCornerEdit& r) {
  ViewState next = r.whole ? segmented_state(state, std::move(layout), std::move(segmented)) : with_layout(state, std::move(layout));
  next.applied = user_corner_json(r);
  return next;
}

ViewState add_corner(const ViewSession& session, const ViewState& state, const nlohmann::json& op) {
  const auto edit = std::get<AddCornerEdit>(parse_op(op));
  PatchLayout layout = state.layout;
  SegmentedLayout segmented;
  const UserCornerEdit r = add_user_corner(layout, edit.at, session.options(), &segmented);
  return user_corner_state(state, std::move(layout), std::move(segmented), r);
}

ViewState remove_corner(const ViewSession& session, const ViewState& state, const nlohmann::json& op) {
  const auto edit = std::get<RemoveCornerEdit>(parse_op(op));
  PatchLayout layout = state.layout;
  SegmentedLayout segmented;
  UserCornerEdit r;
  try {
    r = remove_user_corner(layout, edit.at, session.options(), &segmented);
  } catch (const EditRefused&) {
    throw;
  } catch (const InvalidInputError& e) {
    // A corner the segmentation placed, nearer than any user corner: say that it would come back.
    const std::vector<Vec3>& user = state.layout.user_corners;
    double nearest_user = std::numeric_limits<double>::infinity();
    for (const Vec3& p : user) nearest_user = std::min(nearest_user, (p - edit.at).norm());
    double nearest = std::numeric_limits<double>::infinity();
    CornerId which;
    for (std::size_t c = 0; c < state.layout.corners().size(); ++c) {
      if (!state.layout.corners()[c].alive) continue;
      const double d = (state.layout.corners()[c].point.position(*state.mesh) - edit.at).norm();
      if (d < nearest) nearest = d, which = CornerId(c);
    }
    if (which.valid() && nearest < nearest_user && nearest <= snap_tolerance(*state.mesh, session.options().tiles.snap))
      throw InvalidInputError(std::string(e.what()) + "; corner " + std::to_string(which.value()) +
                              " was placed by the segmentation, not by the user, and would come back: move it instead");
    throw;
  }
  return user_corner_state(state, std::move(layout), std::move(segmented), r);
}

}  // namespace

const std::map<std::string, ViewOp>& view_operations() {
  static const std::map<std::string, ViewOp> ops{
      {"add_corner", add_corner},      {"remove_corner", remove_corner},     {"merge", layout_edit},
      {"split", layout_edit},          {"move_corner", landing_edit},        {"reroute_curve", landing_edit},
      {"replace_segment", layout_edit}, {"quadrangulate", layout_edit}};
  return ops;
}

ViewState with_layout(const ViewState& state, PatchLayout layout) {
  ViewState next;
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

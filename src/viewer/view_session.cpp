#include "viewer/view_session.h"

#include <cmath>

#include "meshfit/core/json_file.h"
#include "meshfit/mesh/mesh_hash.h"
#include "meshfit/segmentation/corners.h"
#include "viewer/view_ops.h"

namespace meshfit::view {

Vec3 op_point(const nlohmann::json& op, const char* key) {
  const std::string name = op.value("op", std::string("op"));
  if (!op.contains(key)) throw MalformedOp(name + ": missing \"" + key + "\" (a point [x, y, z])");
  const nlohmann::json& a = op[key];
  if (!a.is_array() || a.size() != 3) throw MalformedOp(name + ": \"" + key + "\" must be a point [x, y, z]");
  Vec3 p;
  for (int i = 0; i < 3; ++i) {
    if (!a[static_cast<std::size_t>(i)].is_number()) throw MalformedOp(name + ": \"" + key + "\" must be a point [x, y, z] of numbers");
    p[i] = a[static_cast<std::size_t>(i)].get<double>();
    if (!std::isfinite(p[i])) throw MalformedOp(name + ": \"" + key + "\" has a coordinate that is not finite");
  }
  return p;
}

ViewSession::ViewSession(std::shared_ptr<const SurfaceMesh> input, std::vector<CornerPoint> corners, SegmentLayoutOptions options)
    : ViewSession(Empty{}, std::move(input), std::move(options)) {
  std::vector<Vec3> points;
  for (const SnappedCorner& s : snap_corners(*input_, corners, options_.tiles.snap)) points.push_back(s.closest);
  history_.push_back(std::make_shared<const ViewState>(segment(std::move(points))));
}

ViewSession::ViewSession(Empty, std::shared_ptr<const SurfaceMesh> input, SegmentLayoutOptions options)
    : input_(std::move(input)), options_(std::move(options)), input_hash_(mesh_hash(*input_)) {
  options_.tiles.corners.clear();
}

ViewSession ViewSession::from_layout(std::shared_ptr<const SurfaceMesh> input, PatchLayout layout, SegmentLayoutOptions options) {
  ViewSession session(Empty{}, std::move(input), std::move(options));
  if (layout.base_ptr() != session.input_) throw InvalidInputError("the layout is not on the session's input mesh");
  ViewState state;
  state.mesh = session.input_;
  state.cut = layout.cut();
  state.layout = std::move(layout);
  state.mesh_hash = session.input_hash_;
  session.history_.push_back(std::make_shared<const ViewState>(std::move(state)));
  return session;
}

ViewState ViewSession::segment(std::vector<Vec3> user_corners) const {
  SegmentLayoutOptions options = options_;
  options.tiles.corners.clear();
  for (std::size_t i = 0; i < user_corners.size(); ++i)
    options.tiles.corners.push_back({user_corners[i], "user corner " + std::to_string(i)});
  SegmentedLayout segmented = segment_layout(input_, options);

  ViewState state;
  state.mesh = segmented.tiled.mesh;
  state.tiles = std::move(segmented.tiled.tiles);
  state.corner_of_tile = std::move(segmented.rough.corner_of_tile);
  state.refined_because = std::move(segmented.tiled.refined_because);
  state.refined_because.insert(state.refined_because.end(), segmented.refined_because.begin(), segmented.refined_because.end());
  state.cut = segmented.rough.layout.cut();
  validate_layout_or_throw(segmented.rough.layout, &state.cut);
  state.layout = std::move(segmented.rough.layout);
  state.mesh_hash = state.mesh == input_ ? input_hash_ : mesh_hash(*state.mesh);
  return state;
}

void ViewSession::apply(const nlohmann::json& op) {
  if (!op.is_object()) throw MalformedOp("an edit must be a JSON object {\"op\": NAME, ...}");
  if (!op.contains("op") || !op["op"].is_string()) throw MalformedOp("an edit needs \"op\": the operation's name");
  const std::string name = op["op"].get<std::string>();
  const auto& ops = view_operations();
  const auto it = ops.find(name);
  if (it == ops.end()) {
    std::string known;
    for (const auto& [n, f] : ops) known += (known.empty() ? "" : ", ") + n;
    throw InvalidInputError("unknown operation " + json_quoted(name) + " (known: " + known + ")");
  }
  ViewState next = it->second(*this, current(), op);
  next.ops = current().ops;
  next.ops.push_back(op);
  history_.resize(position_ + 1);
  history_.push_back(std::make_shared<const ViewState>(std::move(next)));
  ++position_;
  ++revision_;
}

void ViewSession::undo() {
  if (!can_undo()) throw InvalidInputError("undo: nothing to undo");
  --position_;
  ++revision_;
}

void ViewSession::redo() {
  if (!can_redo()) throw InvalidInputError("redo: nothing to redo");
  ++position_;
  ++revision_;
}

nlohmann::json ViewSession::edit_script() const {
  return {{"format", edits_format}, {"edits", current().ops}};
}

}  // namespace meshfit::view

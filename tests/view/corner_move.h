#pragma once
// A layout edit for the refit tests and benchmarks (no test framework).

#include <exception>
#include <optional>

#include <nlohmann/json.hpp>

#include "viewer/view_session.h"

namespace meshfit::test {

//! {"op": "move_corner", ...}: the first interior corner of the session's layout moved 3 steps along
//! one of its curves (of at least 8 points) where the library accepts the move; nullopt when none.
inline std::optional<nlohmann::json> corner_move(const view::ViewSession& session) {
  const PatchLayout& layout = session.current().layout;
  for (const Curve& c : layout.curves()) {
    if (!c.alive || c.on_mesh_boundary() || c.path.size() < 8) continue;
    const Vec3 to = c.path[3].position(layout.base());  // the segmentation may have refined the mesh
    const nlohmann::json op = {{"op", "move_corner"}, {"corner", c.start.value()}, {"to", {to.x(), to.y(), to.z()}}};
    view::ViewSession trial = session;
    try {
      trial.apply(op);
    } catch (const std::exception&) {
      continue;
    }
    return op;
  }
  return std::nullopt;
}

}  // namespace meshfit::test

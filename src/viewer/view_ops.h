#pragma once
//! \file
//! The edit-script operations a `meshfit view` session applies, by name. Each takes the current
//! state and the operation's JSON and returns the new state, or throws without touching anything.
//!
//! - `{"op": "add_corner", "at": [x, y, z]}`: a user corner at the point of the surface closest
//!   to `at` (paper §2.1), then the automatic segmentation (§2.2–2.3) runs again.
//! - `{"op": "remove_corner", "at": [x, y, z]}`: removes the user corner closest to `at` (within
//!   the snapping tolerance), then segments again. Corners the segmentation placed itself cannot be
//!   removed (they come back); the refusal says which corner was meant.
//!
//! Adding an operation: write `ViewState op(const ViewSession&, const ViewState&, const json&)`
//! and list it in `view_operations()`. Layout edits (merge, split, move_corner, ...) copy the
//! state, apply the library's edit to the copy's layout and re-cut (see `with_layout`).

#include <map>
#include <string>

#include "viewer/view_session.h"

namespace meshfit::view {

//! Every operation, by its edit-script name.
const std::map<std::string, ViewOp>& view_operations();

//! `state` with `layout` in place of its layout (cut again, checked). The tiles are kept only when
//! the layout's mesh is the state's mesh.
//! \throw TopologyError when the layout cannot be cut or is invalid.
ViewState with_layout(const ViewState& state, PatchLayout layout);

}  // namespace meshfit::view

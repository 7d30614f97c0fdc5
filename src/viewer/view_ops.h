#pragma once
//! \file
//! The edit-script operations a `meshfit view` session applies, by name. Each takes the current
//! state and the operation's JSON and returns the new state, or throws without touching anything.
//!
//! Every operation is one of the edit-script format's (docs/edit-scripts.md), parsed by the
//! library's parse_edit_script and applied by the library's own edit on a copy of the layout, so a
//! session's ops replayed by `meshfit fit --edits` give the same layout:
//! - add_corner / remove_corner: add_user_corner / remove_user_corner (paper §2.1, a local edit of
//!   the patches around the corner, or a whole segmentation when that cannot be made); the state's
//!   `applied` says which ({"whole": false, "corner", "replaced", "rebuilt"} or {"whole": true,
//!   "why"}); a whole segmentation's state has its new tiles. Removing a corner the segmentation
//!   placed is refused with the reason that it would come back.
//! - merge, split, replace_segment, quadrangulate: apply_layout_edit (merge_triangles,
//!   split_patch, ...); the tiles are kept.
//! - move_corner, reroute_curve: the library's move_corner / reroute_curve (what apply_layout_edit
//!   calls for them), keeping the tiles; the state's `applied` says where the corner landed
//!   ({"corner", "position", "vertex", "exact", "why"}) or where the curve passes
//!   ({"curve", "position", "vertex", "exact", "why"}); "why" (when not exact) in the user's terms.
//! A refusal (EditRefused, InvalidInputError) leaves the state as it was; an op the format cannot
//! read is MalformedOp.

#include <map>
#include <string>

#include "viewer/view_session.h"

namespace meshfit::view {

//! Every operation, by its edit-script name.
const std::map<std::string, ViewOp>& view_operations();

//! `state` with `layout` in place of its layout (cut again, checked). The tiles are kept only when
//! the layout's mesh is the state's mesh. The ops are not copied (the session appends them).
//! \throw TopologyError when the layout cannot be cut or is invalid.
ViewState with_layout(const ViewState& state, PatchLayout layout);

}  // namespace meshfit::view

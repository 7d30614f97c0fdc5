#pragma once
//! \file
//! The state of a `meshfit view` session: the input mesh, the user corners (paper §2.1), the
//! segmentation made from them (tiles and patch layout, §2.2–2.3) and the history of edits, each
//! one an edit-script operation (`meshfit-edits/1`), with undo and redo.
//!
//! The session knows nothing about HTTP; ViewApi puts it behind routes.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "meshfit/layout/patch_layout.h"
#include "meshfit/layout/segment_layout.h"
#include "meshfit/segmentation/tile_partition.h"

namespace meshfit::view {

//! An operation the request names badly: not an object, a missing or ill-typed field. The
//! request is at fault (HTTP 400), not the layout.
class MalformedOp : public InvalidInputError {
 public:
  using InvalidInputError::InvalidInputError;
};

//! One state of the session. Immutable once made; the history shares them.
//! The user corner points are the layout's (PatchLayout::user_corners).
struct ViewState {
  //! The mesh the layout is on: the input, or a refined copy of it (same surface) when the
  //! segmentation had to refine.
  std::shared_ptr<const SurfaceMesh> mesh;
  //! The tiles of `*mesh`; empty for a layout loaded from a file.
  std::optional<TilePartition> tiles;
  //! Per tile, its layout corner (empty without tiles).
  std::vector<CornerId> corner_of_tile;
  PatchLayout layout;
  CutLayout cut;                            //!< layout.cut()
  std::string mesh_hash;                    //!< mesh_hash(*mesh), so a client can tell when to reload the mesh
  std::vector<std::string> refined_because; //!< per refinement pass of the segmentation, why
  //! The edit-script operations from the start of the session to this state.
  std::vector<nlohmann::json> ops;
  //! How the last of them applied, for the page (view_ops.h says which ops report it); null otherwise.
  nlohmann::json applied;
};

//! An edit-script operation the session can apply: returns the new state, or throws (the session
//! then keeps the state it had).
class ViewSession;
using ViewOp = std::function<ViewState(const ViewSession& session, const ViewState& state, const nlohmann::json& op)>;

class ViewSession {
 public:
  //! Segments `input` with the given user corners.
  //! \throw as segment_layout (InvalidInputError for a corner off the mesh, TopologyError when the
  //!        segmentation fails).
  ViewSession(std::shared_ptr<const SurfaceMesh> input, std::vector<CornerPoint> corners, SegmentLayoutOptions options = {});
  //! Starts from a layout of `input` (e.g. loaded from a file); there are no tiles until an edit
  //! segments the whole mesh again.
  //! \throw InvalidInputError when the layout is not on `input`; TopologyError when it cannot be cut.
  static ViewSession from_layout(std::shared_ptr<const SurfaceMesh> input, PatchLayout layout, SegmentLayoutOptions options = {});

  const SurfaceMesh& input() const { return *input_; }
  const std::shared_ptr<const SurfaceMesh>& input_ptr() const { return input_; }
  const SegmentLayoutOptions& options() const { return options_; }
  const ViewState& current() const { return *history_[position_]; }
  //! The current state, shared (it stays valid, and the same object, while it is in the history).
  const std::shared_ptr<const ViewState>& current_ptr() const { return history_[position_]; }

  //! Applies one edit-script operation (`{"op": NAME, ...}`) and makes the result the current
  //! state; the states that were undone are dropped.
  //! \throw MalformedOp for a request without a string "op" or with ill-typed fields;
  //!        InvalidInputError for an unknown op (the message lists the known ones) and for bad
  //!        arguments the library refuses; TopologyError (EditRefused) when the edit would make the
  //!        layout invalid. The session is unchanged in every case.
  void apply(const nlohmann::json& op);

  bool can_undo() const { return position_ > 0; }
  bool can_redo() const { return position_ + 1 < history_.size(); }
  //! \throw InvalidInputError when there is nothing to undo / redo.
  void undo();
  void redo();
  std::size_t history_position() const { return position_; }
  std::size_t history_size() const { return history_.size(); }
  //! Counts every change of the current state (edits, undo, redo), so a client can tell when to reload.
  std::uint64_t revision() const { return revision_; }

  //! The operations that lead to the current state as an edit script:
  //! `{"format": "meshfit-edits/1", "edits": [op, ...]}` (docs/edit-scripts.md).
  nlohmann::json edit_script() const;

 private:
  //! The segmentation of the input with these user corners (points anywhere within the snapping
  //! tolerance of the surface), as a state with no ops.
  //! \throw as segment_layout.
  ViewState segment(std::vector<Vec3> user_corners) const;

  struct Empty {};  //!< a session with no state yet (the public constructors make the first one)
  ViewSession(Empty, std::shared_ptr<const SurfaceMesh> input, SegmentLayoutOptions options);

  std::shared_ptr<const SurfaceMesh> input_;
  SegmentLayoutOptions options_;
  std::string input_hash_;
  std::vector<std::shared_ptr<const ViewState>> history_;
  std::size_t position_ = 0;
  std::uint64_t revision_ = 0;
};

//! The format tag of edit scripts.
inline constexpr const char* edits_format = "meshfit-edits/1";

//! The point `op[key]`: an array of three finite numbers.
//! \throw MalformedOp naming the op and the key.
Vec3 op_point(const nlohmann::json& op, const char* key);

}  // namespace meshfit::view

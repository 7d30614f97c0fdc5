#pragma once
//! \file
//! Edit scripts: a user's editing session (paper §2.4) as a versioned JSON document that can be
//! replayed on a layout. The format is described in docs/edit-scripts.md:
//!
//! \code{.json}
//! {"format": "meshfit-edits/1",
//!  "edits": [{"op": "move_corner", "corner": 3, "to": [x, y, z]},
//!            {"op": "reroute_curve", "curve": 7, "through": [x, y, z]},
//!            {"op": "replace_segment", "curve": 7, "from": [x, y, z], "to": [x, y, z], "via": [[x, y, z], ...]},
//!            {"op": "add_corner", "at": [x, y, z]},
//!            {"op": "remove_corner", "at": [x, y, z]},
//!            {"op": "merge", "patches": [a, b]},
//!            {"op": "split", "patch": p, "from": [x, y, z], "to": [x, y, z]},
//!            {"op": "quadrangulate"}]}
//! \endcode
//! Elements are named by id (as in the layout file), points by 3D position (snapped to the mesh by
//! each operation). Edits are numbered from 0 in messages. Every edit and the document may carry a
//! "comment" string; any other key is an error.

#include <filesystem>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "meshfit/layout/edit_transaction.h"
#include "meshfit/layout/edit_user_corners.h"
#include "meshfit/layout/segment_layout.h"

namespace meshfit {

//! The format tag written and accepted.
inline constexpr const char* edit_script_format = "meshfit-edits/1";

struct MoveCornerEdit {
  CornerId corner;
  Vec3 to;
};
struct RerouteCurveEdit {
  CurveId curve;
  Vec3 through;
};
struct ReplaceSegmentEdit {
  CurveId curve;
  Vec3 from, to;
  std::vector<Vec3> via;  //!< may be empty: the ends are connected directly
};
struct AddCornerEdit {
  Vec3 at;
};
struct RemoveCornerEdit {
  Vec3 at;  //!< the user corner nearest to it is removed
};
struct MergeEdit {
  PatchId a, b;
};
struct SplitEdit {
  PatchId patch;
  Vec3 from, to;
};
struct QuadrangulateEdit {
  bool walk = true;  //!< QuadrangulateOptions::walk_triangles ("walk": false in the script)
};

using LayoutEdit = std::variant<MoveCornerEdit, RerouteCurveEdit, ReplaceSegmentEdit, AddCornerEdit, RemoveCornerEdit, MergeEdit,
                                SplitEdit, QuadrangulateEdit>;

//! The edit's "op" name ("move_corner", ...).
const char* edit_name(const LayoutEdit& edit);

struct EditScript {
  std::string source;  //!< the file it came from, for messages
  std::vector<LayoutEdit> edits;
};

//! Reads an edit script document.
//! \throw InvalidInputError naming `source`, the edit's index and op, and what is wrong
//!        ("EDITS.json: edit 3 (move_corner): \"corner\" must be a corner id, found a string").
EditScript parse_edit_script(const nlohmann::json& json, const std::string& source);

//! Parses JSON text, then as parse_edit_script.
//! \throw InvalidInputError for text that is not JSON (with the parser's position) or not a script.
EditScript parse_edit_script_text(std::string_view text, const std::string& source);

//! Reads an edit script file.
//! \throw IoError when it cannot be read; InvalidInputError as parse_edit_script_text.
EditScript read_edit_script(const std::filesystem::path& path);

//! The JSON document of a script (parse_edit_script reads it back to the same edits, bitwise).
nlohmann::json edit_script_to_json(const EditScript& script);

struct EditScriptOptions {
  //! For add_corner / remove_corner when they cannot be local edits and segment the whole mesh
  //! again: the segmentation's options (its corner points are replaced by the layout's user corners).
  SegmentLayoutOptions segment;
};

//! The edit that stopped a script: its index (from 0) and op, and why.
class EditScriptError : public InvalidInputError {
 public:
  EditScriptError(const std::string& message, std::size_t index, std::string operation)
      : InvalidInputError(message), index_(index), operation_(std::move(operation)) {}
  std::size_t index() const { return index_; }
  const std::string& operation() const { return operation_; }

 private:
  std::size_t index_;
  std::string operation_;
};

//! An add_corner or remove_corner that segmented the whole mesh again (edit_user_corners.h).
struct WholeSegmentation {
  std::size_t index;  //!< of the edit, from 0
  std::string why;    //!< why it could not be a local edit
};

struct EditScriptReport {
  std::size_t applied = 0;    //!< edits applied (all of them: a script applies whole or not at all)
  bool mesh_changed = false;  //!< an edit refined the mesh: `layout.base_ptr()` is a new mesh
  std::vector<WholeSegmentation> whole_segmentations;  //!< in order
};

//! Applies one edit with the library operation of its kind (move_corner, ...). For add_corner and
//! remove_corner, returns what add_user_corner / remove_user_corner did; an empty result otherwise.
//! \throw as that operation: InvalidInputError, EditRefused.
UserCornerEdit apply_layout_edit(PatchLayout& layout, const LayoutEdit& edit, const EditScriptOptions& options = {});

//! Applies the script's edits in order, all or nothing: at the first edit that fails, `layout` is
//! left as it was before the script.
//! \throw EditScriptError "<source>: edit <i> (<op>): <reason>" for the first edit that fails.
EditScriptReport apply_edit_script(PatchLayout& layout, const EditScript& script, const EditScriptOptions& options = {});

}  // namespace meshfit

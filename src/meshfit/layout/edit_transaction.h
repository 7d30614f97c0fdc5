#pragma once
//! \file
//! Transactional layout edits (paper §2.4). Every editing operation works on a copy of the layout;
//! the copy's winged-edge pointers are recomputed and `validate_layout` is run on it, and only a
//! valid result replaces the layout. A refused edit leaves the layout exactly as it was.

#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "meshfit/core/error.h"
#include "meshfit/layout/patch_layout.h"

namespace meshfit {

//! An edit that would break the layout (crossing curves, a patch with 2 or 5+ sides, a non-disk
//! patch, a curve the plane cannot route, ...). `what()` starts with the operation's name.
class EditRefused : public TopologyError {
 public:
  using TopologyError::TopologyError;
  //! A refusal whose reason names a place on the surface ("two curves would cross at (x, y, z)").
  EditRefused(const std::string& what, std::optional<Vec3> place) : TopologyError(what), place_(std::move(place)) {}
  //! The place the reason names, when it names one.
  const std::optional<Vec3>& place() const { return place_; }

 private:
  std::optional<Vec3> place_;
};

namespace detail {
//! Validates `edited` (after `update_wings`) and throws EditRefused listing every violation.
//! With `cut`, validation checks `edited.cut()` (the same cut the validator would make, plus the
//! faces' patches) and stores it in `*cut`, so a caller that needs the cut mesh next need not cut
//! again; `*cut` is empty when `edited.cut()` throws although validation passed.
void check_edited_layout(PatchLayout& edited, std::string_view operation, std::optional<CutLayout>* cut = nullptr);
}  // namespace detail

//! Applies `edit` (a callable taking `PatchLayout&`) to a copy of `layout` and commits the copy
//! when it is valid. With `cut`, `*cut` receives the committed layout's `cut()`, made while
//! validating (see detail::check_edited_layout), and is left as it was when the edit is refused.
//! \throw EditRefused (prefixed with `operation`) when the edit throws TopologyError or the result
//!        is invalid; InvalidInputError from the edit (unknown ids, bad arguments) passes through.
//!        In every case `layout` is unchanged.
template <class Edit>
void apply_edit(PatchLayout& layout, std::string_view operation, Edit&& edit, std::optional<CutLayout>* cut = nullptr) {
  PatchLayout copy = layout;
  try {
    std::forward<Edit>(edit)(copy);
  } catch (const EditRefused&) {
    throw;
  } catch (const TopologyError& e) {
    throw EditRefused(std::string(operation) + ": " + e.what());
  }
  std::optional<CutLayout> validated;
  detail::check_edited_layout(copy, operation, cut ? &validated : nullptr);
  layout = std::move(copy);
  if (cut) *cut = std::move(validated);
}

//! The live patch / curve / corner with this id.
//! \throw InvalidInputError naming `operation` when there is none (out of range or removed).
const Patch& live_patch(const PatchLayout& layout, PatchId p, std::string_view operation);
const Curve& live_curve(const PatchLayout& layout, CurveId k, std::string_view operation);
const LayoutCorner& live_corner(const PatchLayout& layout, CornerId c, std::string_view operation);

}  // namespace meshfit

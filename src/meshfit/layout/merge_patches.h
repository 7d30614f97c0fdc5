#pragma once
//! \file
//! merge(T1, T2) of paper §2.4: two adjacent triangle patches become one quad patch.

#include "meshfit/layout/edit_transaction.h"
#include "meshfit/layout/patch_layout.h"

namespace meshfit {

//! Merges triangle patches `a` and `b`, which share exactly one curve, into one quad: the shared
//! curve dies, the corners stay. The quad keeps id `a` and starts with the side of `a` after the
//! shared curve; `b` dies. Every other element keeps its id and data. Transactional (apply_edit).
//! \throw InvalidInputError when `a` or `b` names no live patch.
//! \throw EditRefused when a == b, a or b is not a triangle, they share no curve or more than one,
//!        or the quad would be invalid (its four corners not distinct, ...); `layout` is unchanged.
void merge_triangles(PatchLayout& layout, PatchId a, PatchId b);

namespace detail {
//! merge_triangles without the transaction and the final validation (for compound operations);
//! the caller runs update_wings and validates. Same refusals.
void merge_triangles_unchecked(PatchLayout& layout, PatchId a, PatchId b);
//! The curves two patches share.
std::vector<CurveId> shared_curves(const PatchLayout& layout, PatchId a, PatchId b);
}  // namespace detail

}  // namespace meshfit

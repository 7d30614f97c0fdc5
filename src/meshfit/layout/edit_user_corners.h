#pragma once
//! \file
//! Adding and removing user corner points (paper §2.1) and segmenting again (§2.1–2.3).
//!
//! The layout keeps the user's corner points (PatchLayout::user_corners). Changing them runs the
//! automatic segmentation (segment_layout) again on the layout's mesh with the new points, and the
//! new layout replaces the old one whole: every id is the new layout's, and earlier edits of the old
//! layout are gone (they were edits of a different segmentation).
//!
//! Where the segmentation has to refine the mesh (see segment_layout), the new layout belongs to the
//! refined mesh: `layout.base_ptr()` is then a new mesh (the old one's vertices first, same surface),
//! and saving the layout also needs that mesh saved to load it again.

#include "meshfit/layout/edit_transaction.h"
#include "meshfit/layout/segment_layout.h"

namespace meshfit {

//! Adds the corner point `at` (snapped to the closest point of the mesh, snap_corners' default
//! tolerance) to the layout's user corners and segments again with `options` (whose
//! `tiles.corners` are replaced by the user corners).
//! \throw InvalidInputError when `at` is off the mesh, or on the same face as another user corner.
//! \throw EditRefused when the segmentation fails (its reason is given); the layout is unchanged then.
//! When `segmentation` is given, it receives the rest of the new segmentation (its tiles, why the mesh
//! was refined; its `rough.layout` is moved into `layout`), for callers that show the tiles.
void add_user_corner(PatchLayout& layout, const Vec3& at, const SegmentLayoutOptions& options = {},
                     SegmentedLayout* segmentation = nullptr);

//! Removes the user corner nearest to `at` and segments again (as add_user_corner).
//! \throw InvalidInputError when there is no user corner within 1% of the mesh's bounding-box
//!        diagonal of `at` (the nearest and its distance are given).
//! \throw EditRefused when the segmentation fails; the layout is unchanged then.
void remove_user_corner(PatchLayout& layout, const Vec3& at, const SegmentLayoutOptions& options = {},
                        SegmentedLayout* segmentation = nullptr);

//! Replaces the layout by the automatic segmentation of its mesh with its user corners.
//! \throw InvalidInputError for user corners off the mesh or two on one face.
//! \throw EditRefused when the segmentation fails; the layout is unchanged then.
void resegment(PatchLayout& layout, const SegmentLayoutOptions& options = {});

}  // namespace meshfit

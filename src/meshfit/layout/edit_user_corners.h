#pragma once
//! \file
//! Adding and removing user corner points (paper §2.1), as local edits (§2.4's "local modify").
//!
//! The layout keeps the user's corner points (PatchLayout::user_corners). A new corner takes over
//! the patches its tile would take in the segmentation: the patch it lies in (every patch around
//! the vertex it goes on, when that vertex is on a curve) and, growing outwards, every neighbour
//! whose centre is nearer to the new corner than that patch's own corners are on average — the
//! layout's analogue of the tiles of §2.2 re-grown around a new site, whose dual is the
//! Bowyer–Watson cavity of a Delaunay triangulation. Those patches become one region, which the
//! new corner splits into a fan of triangles, one per corner on the region's boundary, the curves
//! straight lines in the region's Tutte embedding. Removing a user corner merges the patches
//! around it and splits the region again into quads (and one triangle when the count is odd)
//! along the shortest diagonals. Everything outside the region keeps its ids, paths and earlier
//! edits; the new patches and curves get new ids.
//!
//! When the region cannot be made (the corner would go on the mesh boundary, the patches around it
//! do not form a disk, no route for a curve, the corner was moved away from the user's point) the
//! whole mesh is segmented again with the new set of user corners (segment_layout) and the result
//! says so: then every id is the new layout's and earlier edits are gone. Where that segmentation
//! has to refine the mesh, the new layout belongs to the refined mesh: `layout.base_ptr()` is then
//! a new mesh (the old one's vertices first, same surface), and saving the layout also needs that
//! mesh saved to load it again.

#include <string>
#include <vector>

#include "meshfit/layout/edit_transaction.h"
#include "meshfit/layout/segment_layout.h"

namespace meshfit {

//! What adding or removing a user corner did.
struct UserCornerEdit {
  //! The corner added (add_user_corner) or removed (remove_user_corner); invalid after a whole
  //! segmentation.
  CornerId corner;
  std::vector<PatchId> replaced;  //!< the patches the edit took (the first id is reused), ascending
  std::vector<PatchId> rebuilt;   //!< the patches it made in their place, ascending
  bool whole = false;             //!< the whole mesh was segmented again
  std::string why_whole;          //!< why the local edit could not be made (when `whole`)
};

//! Adds the corner point `at` (snapped to the closest point of the mesh, snap_corners' default
//! tolerance) to the layout's user corners and rebuilds the patches around it (see the file
//! comment); when that cannot be done, segments the whole mesh again with `options` (whose
//! `tiles.corners` are replaced by the user corners).
//! \throw InvalidInputError when `at` is off the mesh, on the same face as another user corner, or
//!        on a face whose every vertex is a corner already.
//! \throw EditRefused when the whole segmentation fails (its reason is given); the layout is
//!        unchanged then.
//! When `segmentation` is given and the whole mesh was segmented again, it receives the rest of
//! the new segmentation (its tiles, why the mesh was refined; its `rough.layout` is moved into
//! `layout`), for callers that show the tiles.
UserCornerEdit add_user_corner(PatchLayout& layout, const Vec3& at, const SegmentLayoutOptions& options = {},
                               SegmentedLayout* segmentation = nullptr);

//! Removes the user corner nearest to `at` and rebuilds the patches around it, or segments the
//! whole mesh again (as add_user_corner).
//! \throw InvalidInputError when there is no user corner near `at`: within 1% of the mesh's
//!        bounding-box diagonal, or twice the longest edge of the face under `at` when that is
//!        more (the nearest and its distance are given).
//! \throw EditRefused when the whole segmentation fails; the layout is unchanged then.
UserCornerEdit remove_user_corner(PatchLayout& layout, const Vec3& at, const SegmentLayoutOptions& options = {},
                                  SegmentedLayout* segmentation = nullptr);

//! Per user corner (in order), the layout corner standing for it: the live corner nearest to its
//! point within 1% of the mesh's bounding-box diagonal or twice the longest edge of the face it
//! lies on, whichever is more; invalid when there is none (it was moved away, or the layout was
//! made without it).
std::vector<CornerId> user_corner_ids(const PatchLayout& layout);

//! Replaces the layout by the automatic segmentation of its mesh with its user corners.
//! \throw InvalidInputError for user corners off the mesh or two on one face.
//! \throw EditRefused when the segmentation fails; the layout is unchanged then.
void resegment(PatchLayout& layout, const SegmentLayoutOptions& options = {});

}  // namespace meshfit

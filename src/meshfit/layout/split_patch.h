#pragma once
//! \file
//! split(P, a, b) of paper §2.4: a patch is cut in two by a new curve between two points of its
//! boundary. The paper's uses: a too-large quad into two quads; a triangle into a quad and a
//! triangle (whose neighbour across the split curve becomes a quad).

#include <vector>

#include "meshfit/layout/edit_transaction.h"
#include "meshfit/layout/patch_layout.h"

namespace meshfit {

struct SplitOptions {
  //! Smooth the new curve by plane intersection (§2.3): the plane through a, b and the middle of
  //! the straight route, kept when it stays inside the patch and is not much longer.
  bool smooth = true;
  //! A plane curve longer than this many times the straight route is not taken.
  double max_length_ratio = 1.2;
  //! For the 3D-position variant: how far a position may be from the patch's boundary
  //! (0: twice the mean edge length of the mesh).
  double max_snap_distance = 0;
};

struct SplitResult {
  PatchId kept;                     //!< the input patch: the part from a counter-clockwise to b
  PatchId added;                    //!< the new patch: the part from b counter-clockwise to a
  CurveId curve;                    //!< the new curve, from b to a (kept on its left)
  std::vector<CornerId> new_corners;  //!< for a and b (in that order) when they were inside a curve
  //! Per new corner, the curve that was split there: it keeps the part from its start to the new
  //! corner, and `split_off` (same index) is the new curve from the corner to its old end.
  std::vector<CurveId> split_curves, split_off;
  bool smoothed = false;            //!< the new curve is the plane curve (else the straight route)
  double snap_distance_a = 0, snap_distance_b = 0;  //!< 3D variant: how far a and b were moved
};

//! Splits live patch p by a new curve from a to b. Each point is a corner of p or a point of the
//! path of one of p's sides (compared with same_point); they must not lie on a common side. A point
//! inside a curve becomes a new corner and the curve is split there (see SplitResult), so the patch
//! across it gains a side: a triangle becomes a quad, a quad would become a pentagon (refused).
//! The new curve runs inside p: a straight segment in p's Tutte embedding in the cut mesh (which
//! cannot meet p's boundary), replaced by the plane curve through a, b and its middle when that
//! is valid (options.smooth). Untouched elements keep their ids. Transactional (apply_edit).
//! \throw InvalidInputError when p is no live patch or a / b is not on its boundary.
//! \throw EditRefused when a and b lie on a common side, no route exists, or the result is invalid
//!        (a pentagon, ...); `layout` is unchanged.
SplitResult split_patch(PatchLayout& layout, PatchId p, const SurfacePoint& a, const SurfacePoint& b, const SplitOptions& options = {});

//! A position snapped to a patch's boundary: the nearest of its corners and the points of its
//! sides' paths.
struct BoundarySnap {
  SurfacePoint point;
  double distance = 0;
};
//! \throw InvalidInputError when p is no live patch or `x` is farther than `max_distance` from
//!        every boundary point (the message says how far).
BoundarySnap snap_to_patch_boundary(const PatchLayout& layout, PatchId p, const Vec3& x, double max_distance);

//! split_patch with a and b given as 3D positions, snapped to p's boundary within
//! options.max_snap_distance (the distances are in the result).
//! \throw as split_patch and snap_to_patch_boundary.
SplitResult split_patch(PatchLayout& layout, PatchId p, const Vec3& a, const Vec3& b, const SplitOptions& options = {});

}  // namespace meshfit

#pragma once
//! \file
//! Modifying boundary curves (paper §2.4): re-routing a whole curve through a point, and replacing
//! a part of a curve by a new segment through given points.

#include <vector>

#include "meshfit/layout/edit_transaction.h"

namespace meshfit {

//! Re-routes the whole interior curve `k` through the mesh vertex nearest to `through` (snapped as
//! move_corner snaps): the intersection of the mesh with the plane through the curve's two ends and
//! that vertex, walked from the start to that vertex and on to the end inside the curve's two
//! patches. Where that plane does not cut the surface (the three points collinear, or the plane
//! nearly tangent, as on a flat region), each half is the normal section through its own ends.
//! \throw InvalidInputError for an unknown curve, or `through` off the mesh.
//! \throw EditRefused for a curve on the mesh boundary, a point at one of its ends, a plane that does
//!        not reach it inside the two patches, or an invalid result; the layout is unchanged then.
void reroute_curve(PatchLayout& layout, CurveId k, const Vec3& through);

//! Replaces the part of the interior curve `k` between two of its points — the points of its path
//! nearest to `from` and `to` — by a new segment through `via` (each snapped to its nearest mesh
//! vertex, in order from `from` to `to`). Each piece of the new segment, between consecutive points,
//! is walked inside the curve's two patches along a plane: with no via points, the plane through the
//! two ends and the middle (by length) of the old segment, or the normal section through the ends;
//! with via points, the normal section through each piece's ends (the plane containing the mean
//! surface normal there: on a sphere, the great circle).
//! \throw InvalidInputError for an unknown curve, a point off the mesh, or `from` and `to` landing on
//!        the same point of the curve.
//! \throw EditRefused for a curve on the mesh boundary, a piece no plane can route inside the
//!        patches, or an invalid result (the new segment crossing another curve, or itself); the
//!        layout is unchanged then.
void replace_segment(PatchLayout& layout, CurveId k, const Vec3& from, const Vec3& to, const std::vector<Vec3>& via = {});

}  // namespace meshfit

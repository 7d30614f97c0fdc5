#pragma once
//! \file
//! Modifying boundary curves (paper §2.4): re-routing a whole curve through a point, and replacing
//! a part of a curve by a new segment through given points.

#include <string>
#include <vector>

#include "meshfit/layout/edit_transaction.h"

namespace meshfit {

//! Where a re-route made the curve pass.
struct CurveReroute {
  SurfacePoint through;        //!< the mesh vertex the curve now passes through
  bool exact = false;          //!< whether it is the one asked for (the vertex nearest `through`)
  std::string why_not_exact;   //!< when not exact: why, in the user's terms
};

//! Re-routes the whole interior curve `k` through the mesh vertex nearest to `through` (snapped as
//! move_corner snaps), or, when that vertex is outside the curve's two patches (or on another
//! curve), through their vertex nearest the snapped point: the intersection of the mesh with the
//! plane through the curve's two ends and that vertex, walked from the start to that vertex and on
//! to the end inside the curve's two patches. Where that plane does not cut the surface (the three
//! points collinear, or the plane nearly tangent, as on a flat region), each half is the normal
//! section through its own ends. When neither reaches, or the result breaks the layout, the curve
//! is routed as shortest paths along mesh edges inside the two patches (the paper's local
//! modification, §2.4): from where its old path leaves its start to the vertex and on to where the
//! old path enters its end. The result depends only on the layout and `through`.
//! \throw InvalidInputError for an unknown curve, or `through` off the mesh.
//! \throw EditRefused for a curve on the mesh boundary, a point at one of its ends, or when neither
//!        way gives a valid layout, with the reason in the user's terms and the place it names as
//!        EditRefused::place; the layout is unchanged then.
CurveReroute reroute_curve(PatchLayout& layout, CurveId k, const Vec3& through);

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

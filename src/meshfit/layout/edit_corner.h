#pragma once
//! \file
//! Dragging a corner (paper §2.4, Fig. 4): the corner moves to a mesh vertex and every curve at it
//! is re-routed by plane intersection inside the patches around it.

#include "meshfit/layout/edit_transaction.h"

namespace meshfit {

//! Moves corner `c` to the mesh vertex nearest to `to` and re-routes its curves.
//!
//! Where the corner goes: `to` is snapped to the closest point of the mesh (snap_corners' default
//! tolerance), then to that face's nearest vertex. A corner on the mesh boundary moves along the
//! boundary only, to the vertex nearest that point on its two boundary curves (which are split
//! there anew); an interior corner may not move onto the boundary.
//!
//! How the curves run (the paper's rule, read from §2.4): every interior curve from the corner's new
//! position A to its far end B is the intersection of the mesh with a plane, walked inside the patches
//! around the corner (the base faces they cover before the move):
//! - even valence (an interior corner with 2m curves): the plane through A, B and C, the far end of
//!   the opposite curve (m places further round the corner), so each pair of opposite curves stays one
//!   smooth line through A (Fig. 4a);
//! - odd valence, and interior curves at a boundary corner: the plane through A, B and M', the point of
//!   those patches closest to the midpoint of the straight segment AB ("project the middle point of
//!   the straight line connecting A and B to M", Fig. 4b).
//! When that plane is degenerate (A, B and C or M' collinear), nearly tangent to the surface at A or
//! B (on a flat region the paper's plane is the surface's own plane), or its walk fails, the normal
//! section through A and B (the plane containing the mean surface normal at them) is tried.
//! Of the two ways a plane leaves A, the one reaching B inside the patches is taken. Boundary curves
//! keep following the boundary.
//! \throw InvalidInputError for an unknown corner, or `to` off the mesh.
//! \throw EditRefused when a curve cannot be routed (its planes' failures are listed), the corner
//!        would move onto the boundary or outside its patches, or the result is not a valid layout.
//!        The layout is unchanged then; otherwise only the corner and its curves change.
void move_corner(PatchLayout& layout, CornerId c, const Vec3& to);

}  // namespace meshfit

#pragma once
//! \file
//! Dragging a corner (paper §2.4, Fig. 4): the corner moves to a mesh vertex and every curve at it
//! is re-routed by plane intersection inside the patches around it.

#include <string>
#include <vector>

#include "meshfit/layout/edit_transaction.h"

namespace meshfit {

//! Where a move put the corner.
struct CornerMove {
  SurfacePoint landed;         //!< the corner's new point (a mesh vertex)
  bool exact = false;          //!< whether it is the point asked for (below)
  std::string why_not_exact;   //!< when not exact: why the point asked for is not allowed, in the user's terms
};

//! Where a corner may be moved to (move_corner's rule below): the mesh vertices a move takes as its
//! goal as asked, sorted by index.
struct CornerMoveRegion {
  bool on_boundary = false;     //!< the corner is on the mesh boundary and moves along it
  std::vector<Vertex> vertices; //!< interior corner: the vertices inside its patches, off the mesh boundary
                                //!< and the other curves (its own place included); boundary corner: the
                                //!< vertices of its two boundary curves between their far ends
};

//! The region corner `c` may be moved to. A move to one of its vertices may still land short of it
//! when the curves cannot be routed there (move_corner).
//! \throw InvalidInputError for an unknown corner; EditRefused when the corner's curves and patches
//!        do not go round it as a layout's do.
CornerMoveRegion corner_move_region(const PatchLayout& layout, CornerId c);

//! Moves corner `c` to the mesh vertex nearest to `to`, or as near it as the layout allows, and
//! re-routes its curves.
//!
//! Where the corner goes: `to` is snapped to the closest point of the mesh (snap_corners' default
//! tolerance), then to that face's nearest vertex: the goal. A corner on the mesh boundary moves
//! along the boundary only, to the vertex nearest that point on its two boundary curves (which are
//! split there anew). An interior corner stays inside its patches (the patches around it, off the
//! mesh boundary): a goal outside them is replaced by their vertex nearest the snapped point. When
//! the curves cannot be routed to the goal (below) or the layout would break there, the corner
//! lands at the last point allowed on the way from its place to the goal: the shortest path along
//! mesh edges inside its patches (along the boundary for a boundary corner), searched by bisection
//! (the goal refused, the midpoint tried: allowed, the search goes on beyond it; refused, before
//! it). The result depends only on the layout and `to`, so an edit script that records the request
//! replays to the same layout.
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
//! Of the two ways a plane leaves A, the one reaching B inside the patches is taken. When a curve
//! cannot be routed so, or the routed curves break the layout, all the interior curves at the corner
//! are routed instead as shortest paths along mesh edges inside its patches, one after the other,
//! each keeping off the ones before (the paper's local modification). Boundary curves keep
//! following the boundary.
//! \throw InvalidInputError for an unknown corner, or `to` off the mesh.
//! \throw EditRefused when the corner cannot move at all towards the goal, with the reason in the
//!        user's terms ("the corner cannot leave its patches here", "two curves would cross at
//!        (x, y, z)", ...) and the place it names as EditRefused::place. The layout is unchanged then; otherwise only the corner and its curves change.
CornerMove move_corner(PatchLayout& layout, CornerId c, const Vec3& to);

}  // namespace meshfit

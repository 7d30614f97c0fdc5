#pragma once
//! \file
//! The B-rep of a fitted patch network: one untrimmed B-spline face per patch, one edge per curve
//! shared by the faces on its two sides, one vertex per corner; a shell per connected component,
//! and a solid for each closed one.

#include <array>
#include <vector>

#include "meshfit/export/brep_shape.h"
#include "meshfit/fit/fit_patches.h"
#include "meshfit/layout/patch_layout.h"

namespace meshfit {

//! Per patch, its 4 sides counter-clockwise (FitInput::patch_sides, fit_input.h's domain convention).
using PatchSides = std::vector<std::array<PatchSide, 4>>;

//! Builds the shape of `network` on the topology `sides`:
//! - face p: patch p as a Geom_BSplineSurface (knots with multiplicities from its knot vector),
//!   natural orientation (its normal S_u x S_v), bounded by one wire of its 4 sides;
//! - edge c: curve c's B-spline (the patches' common boundary control points) on [0, 1], with on
//!   each face its side of the unit square as a 2D line (both, for a curve on two sides of one
//!   patch), so S(pcurve(t)) and the edge curve agree to rounding;
//! - vertex: one per corner control point, shared by the edges that end there.
//! Faces sharing a curve are thus joined along the same edge by construction (no sewing, no
//! tolerance-based merging). Patches connected through shared curves form one shell; a shell in
//! which every curve is on two sides is closed and becomes a solid, reversed first when its control
//! net encloses a negative volume (the patches' normals point inward) so that the solid is not
//! inside out. One solid or shell is returned as itself, several as a compound (solids first, in
//! order of their lowest patch).
//! \throw InvalidInputError when `sides` does not match the network (patch count, curve ids
//!        without control points, a curve on more than two sides).
BrepShape build_brep(const PatchNetwork& network, const PatchSides& sides);

}  // namespace meshfit

#pragma once
//! \file
//! Numbering of a quad patch network's control points as the global least squares' unknowns
//! (paper §3.2, Step 1): corners shared by all patches around them, curve-interior control points
//! by the curve's two patches, the rest owned by one patch.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "meshfit/fit/fit_input.h"

namespace meshfit {

//! Patch-local control points to global unknowns.
//! Unknowns are numbered corners first (in order of first appearance over the curves' ends), then
//! each curve's n - 2 interior control points (curve order), then each patch's (n-2)^2 interior ones.
//! With boundary_rows = 2, the patches' interior control points next to a side (those P_ij, 1 <=
//! i, j <= n - 2, with i or j equal to 1 or n - 2) come first, patch by patch in local order, then
//! the rest of each patch's interior: the unknowns a G1 condition across a curve ties to the other
//! patch are then all numbered before the ones only their own patch uses (PatchFitter's condensation).
struct ControlPointMap {
  int degree = 3;
  int n = 0;  //!< control points per side, the same for every patch and both directions
  //! Rows of control points along each side numbered before a patch's own interior: 1 (the sides)
  //! or 2 (also the next row inside).
  int boundary_rows = 1;
  std::size_t n_unknowns = 0;
  std::size_t n_corners = 0;
  //! patch[p][i * n + j]: unknown of patch p's control point P_ij (i along u, j along v).
  std::vector<std::vector<std::int32_t>> patch;
  //! curve[c][k]: unknown of curve c's k-th control point, k = 0 at the curve's start; empty for an
  //! unused curve id. The side k of a patch holds these in its own direction (reversed when
  //! backward), in the row/column given by fit_input.h's domain convention.
  std::vector<std::vector<std::int32_t>> curve;
};

//! \pre validate_fit_input passed, n >= degree + 1, degree >= 1, boundary_rows 1 or 2.
ControlPointMap number_control_points(const FitInput& input, int n, int degree = 3, int boundary_rows = 1);

//! Patch-local index i * n + j of the control point that is the k-th (in the side's traversal
//! order) control point of side `side`.
int side_control_point(int side, int k, int n);

}  // namespace meshfit

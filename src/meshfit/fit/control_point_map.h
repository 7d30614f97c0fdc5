#pragma once
//! \file
//! Numbering of a quad patch network's control points as the global least squares' unknowns
//! (paper §3.2, Step 1): corners shared by all patches around them, curve-interior control points
//! by the curve's two patches, the rest owned by one patch.
//!
//! Control point counts per strip: in an all-quad layout a patch's opposite sides (0 and 2, along
//! u; 1 and 3, along v) have the same count, and a curve has one count for both patches it bounds,
//! so counts are a property of strips, the classes of curves joined by those two relations
//! (curve_strips). A patch has n_u by n_v control points, n_u its side 0's strip count and n_v its
//! side 1's; every curve of a strip has its count. Shared curves stay bitwise shared whatever the
//! counts, and refining one strip leaves the others as they are.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "meshfit/fit/fit_input.h"

namespace meshfit {

//! The strips of a quad layout: strip[c] for each curve id (-1 for an unused id), ids 0..count-1
//! numbered in order of their first curve. A strip may close on itself or cross itself (a patch
//! with both directions in one strip: then n_u == n_v there).
struct CurveStrips {
  std::vector<std::int32_t> strip;
  std::size_t count = 0;
};
//! \pre validate_fit_input passed.
CurveStrips curve_strips(const FitInput& input);

//! Patch-local control points to global unknowns.
//! Unknowns are numbered corners first (in order of first appearance over the curves' ends), then
//! each curve's interior control points (curve order), then each patch's interior ones.
//! With boundary_rows = 2, the patches' interior control points next to a side (those P_ij, 1 <=
//! i <= n_u - 2, 1 <= j <= n_v - 2, with i or j on the first or last such row) come first, patch by
//! patch in local order, then the rest of each patch's interior: the unknowns a G1 condition across
//! a curve ties to the other patch are then all numbered before the ones only their own patch uses
//! (PatchFitter's condensation).
struct ControlPointMap {
  int degree = 3;
  //! Control points per patch: size[p] = {n_u, n_v}.
  std::vector<std::array<int, 2>> size;
  //! Rows of control points along each side numbered before a patch's own interior: 1 (the sides)
  //! or 2 (also the next row inside).
  int boundary_rows = 1;
  std::size_t n_unknowns = 0;
  std::size_t n_corners = 0;
  //! patch[p][i * n_v + j]: unknown of patch p's control point P_ij (i along u, j along v).
  std::vector<std::vector<std::int32_t>> patch;
  //! curve[c][k]: unknown of curve c's k-th control point, k = 0 at the curve's start; empty for an
  //! unused curve id. The side k of a patch holds these in its own direction (reversed when
  //! backward), in the row/column given by fit_input.h's domain convention.
  std::vector<std::vector<std::int32_t>> curve;

  int n_u(std::size_t p) const { return size[p][0]; }
  int n_v(std::size_t p) const { return size[p][1]; }
  //! The count every patch has in both directions, or 0 when the counts differ.
  int uniform_count() const;
  //! The largest count of any patch side.
  int max_count() const;
};

//! Every strip with n control points.
//! \pre validate_fit_input passed, n >= degree + 1, degree >= 1, boundary_rows 1 or 2.
ControlPointMap number_control_points(const FitInput& input, int n, int degree = 3, int boundary_rows = 1);
//! Strip s (of `strips`) with strip_counts[s] control points.
//! \pre as above, strip_counts.size() == strips.count, every count >= degree + 1.
ControlPointMap number_control_points(const FitInput& input, const CurveStrips& strips, const std::vector<int>& strip_counts,
                                      int degree = 3, int boundary_rows = 1);

//! Patch-local index i * n_v + j of the control point that is the k-th (in the side's traversal
//! order) control point of side `side` of an n_u by n_v patch.
int side_control_point(int side, int k, int n_u, int n_v);
//! The same for an n by n patch.
inline int side_control_point(int side, int k, int n) { return side_control_point(side, k, n, n); }
//! The control points along side `side` of an n_u by n_v patch: n_u on sides 0 and 2, n_v on 1 and 3.
inline int side_count(int side, int n_u, int n_v) { return side % 2 == 0 ? n_u : n_v; }
//! The local index step from a side's control point to the next one inside the patch.
int inward_offset(int side, int n_v);

}  // namespace meshfit

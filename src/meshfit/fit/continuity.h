#pragma once
//! \file
//! Tangent continuity of a fitted patch network: which curves the mesh is smooth across (the rest
//! are creases and stay C0), the linear G1 conditions the global least squares adds across smooth
//! curves (patch_fitter.h's penalty terms), and the normal jumps of a network measured along every
//! shared curve.
//!
//! The G1 conditions across a curve C shared by patches A and B (clamped uniform knots; both have
//! the curve's n control points along it, control_point_map.h): with A_k, B_k the control points
//! next to the curve's C_k in each patch (k along the curve), the cross-boundary derivatives are
//! D_A = p m_A sum N_k (A_k - C_k), m_A its knot spans across the curve, likewise D_B, and the
//! conditions are, per k, with a = m_A / m, b = m_B / m, c = (n - p) / m (m the largest of the
//! three spans, so all are 1 when the counts agree),
//!     a (A_k - C_k) + b (B_k - C_k) = 0                   for 0 < k < n - 1 (C1 with scale 1),
//!     a (A_0 - C_0) + b (B_0 - C_0) = l0 c (C_1 - C_0)    at the start corner,
//!     likewise at the end corner with l1 and C_(n-2) - C_(n-1).
//! (A_0 - C_0 is the first leg of A's other side at the corner, which has A's spans across.)
//! They have scalar coefficients, so they are linear in the control points and the same for x, y
//! and z: the one normal matrix with three right-hand sides stays. The corner condition reads
//! t_prev + t_next = l t for the first legs t of the corner's curves: with l = 2 cos(2 pi / m) at a
//! corner inside m smooth patches the legs are an affine image of a regular m-gon's rays, so all of
//! them lie in one plane, a common tangent plane for all patches around the corner; valence 4 gives
//! l = 0, C1. In a smooth sector of k patches between creases or the mesh boundary, of total angle
//! Theta in the mesh, l = 2 cos(Theta / k) (rays at equal angles across the sector).
//!
//! Where every corner has valence 4 the conditions make neighbours exactly C1. Next to a corner of
//! another valence the surfaces are G1 at the corner and from the first interior knot on, but not
//! in between: D_A + D_B = N_0 l0 (C_1 - C_0) (p / h) there, parallel to C' only at the corner.
//! Exact G1 there needs more freedom than one uniform knot vector has (Peters; the product of a
//! scale and C' is not a C2 cubic spline): asking for it with a scale function over the first span
//! flattens the curve at the first knot and costs the fit several times its C0 deviation. Both
//! rows at a valence-2 corner have no condition (G1 there would collapse the legs).
//!
//! The conditions enter the least squares as a heavily weighted penalty (the sum of their squared
//! residuals times the weight over n), since a fit with fixed curves may make them inconsistent.
//! So the twist rows (k = 1) around a corner of even valence other than 4 keep theirs too: as exact
//! constraints they would be singular (the vertex-enclosure constraint), as a penalty beside the
//! data and the thin plate they are a least-squares compromise, and without them nothing would
//! relate the two patches across the curve in the first span next to such a corner.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "meshfit/fit/control_point_map.h"
#include "meshfit/fit/fit_input.h"
#include "meshfit/mesh/surface_mesh.h"

namespace meshfit {

struct PatchNetwork;

//! How patches meet across smooth curves: g1 (tangent planes agree, the default) or c0 (positions
//! only, the paper's fit).
enum class Continuity { c0, g1 };
const char* continuity_name(Continuity c);

//! The patch sides a curve id is.
struct CurveSideRef {
  std::size_t patch = 0;
  int side = 0;
  bool forward = true;
};
std::vector<std::vector<CurveSideRef>> curve_side_refs(const FitInput& input);

//! A curve as the mesh sees it.
struct CurveClass {
  std::size_t sides = 0;  //!< patch sides on it: 0 for an unused id, 1 on the mesh boundary, 2 shared
  //! Median over the chain's edges of the angle between the two faces' normals, degrees (0 unless shared).
  double dihedral = 0;
  //! Shared, and more than half of its edges are sharper than the crease angle: it stays C0.
  bool crease = false;
  bool smooth() const { return sides == 2 && !crease; }
};

//! Per curve id of `input`, its class for `crease_angle` (degrees, in (0, 180)).
std::vector<CurveClass> classify_curves(const SurfaceMesh& mesh, const FitInput& input, double crease_angle);

//! One curve's G1 conditions: the curve, its two sides and the corner scales at its start and end
//! (l0, l1 of the file comment).
struct G1Curve {
  std::size_t curve = 0;
  CurveSideRef a, b;
  double start_scale = 0, end_scale = 0;
  //! Whether the corner row (the legs) and the twist row (the next control points) at each end
  //! have their condition.
  std::array<bool, 2> start_rows{true, true}, end_rows{true, true};
};

//! The G1 conditions of every smooth curve, with the corner scales from the fan of patches around
//! each corner (see the file comment; the sector's angle is the mesh's face angles at the corner).
std::vector<G1Curve> g1_curves(const SurfaceMesh& mesh, const FitInput& input, const std::vector<CurveClass>& classes);

//! A quadratic form x^T M x over some unknowns, the same for x, y and z.
struct QuadraticTerm {
  std::vector<std::int32_t> unknowns;  //!< may repeat an unknown (its entries then add up)
  std::vector<double> matrix;          //!< dense, symmetric, unknowns.size() squared, row-major
};

//! The G1 penalty of one curve as a quadratic form in its unknowns (the curve's control points and
//! both patches' rows next to it): weight / n times the sum of the squared residuals of its
//! conditions (the file comment).
QuadraticTerm g1_penalty(const ControlPointMap& map, const G1Curve& g, double weight);

//! Normal jumps of a network along its shared curves, in degrees.
struct CurveContinuity {
  bool shared = false, crease = false;
  double dihedral = 0;  //!< the mesh's (CurveClass::dihedral)
  double max_jump = 0, median_jump = 0;
};

struct ContinuityReport {
  Continuity continuity = Continuity::g1;  //!< as asked
  double crease_angle = 0;                 //!< degrees, as asked
  std::vector<CurveContinuity> curves;     //!< per curve id
  std::size_t smooth_curves = 0, crease_curves = 0;
  std::size_t g1_curves = 0;  //!< curves the fit constrained (0 for c0)
  //! Over every sample of every smooth curve (samples_per_curve each, ends included).
  std::size_t smooth_samples = 0;
  double smooth_median = 0, smooth_p95 = 0, smooth_max = 0;
  //! Where smooth_max is: the curve id and the point of the first patch's surface there (the
  //! curve is invalid when there is no smooth curve).
  std::size_t smooth_max_curve = static_cast<std::size_t>(-1);
  Vec3 smooth_max_point = Vec3::Zero();
  //! Over crease curves: the largest |median jump - the mesh's dihedral|.
  double crease_max_difference = 0;
};

//! Samples per curve of measure_continuity: uniform in the curve's parameter, the ends moved
//! continuity_corner_offset inside: a patch corner whose two sides leave it in one line (as G1
//! makes them at a corner of valence 2) has no normal there, the limit along the side is the
//! surface's.
inline constexpr int continuity_samples_per_curve = 33;
inline constexpr double continuity_corner_offset = 1e-4;

//! The normal jumps of `network` along every shared curve of `input`: at each sample, the angle
//! between the two patches' unit normals S_u x S_v (both point outside, fit_input.h's convention).
ContinuityReport measure_continuity(const PatchNetwork& network, const FitInput& input, const std::vector<CurveClass>& classes,
                                    Continuity continuity, double crease_angle);

}  // namespace meshfit

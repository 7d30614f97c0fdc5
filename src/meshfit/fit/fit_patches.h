#pragma once
//! \file
//! Fitting a network of clamped uniform B-spline patches to a mesh split into quad patches
//! (paper §3): initial parameters, global least squares with shared boundary unknowns (exact C0),
//! thin-plate fairness, parameter correction, and resolution by control point count or tolerance:
//! per strip of patches (control_point_map.h), so that resolution goes where the error is.

#include <atomic>
#include <functional>
#include <optional>
#include <vector>

#include "meshfit/fit/continuity.h"
#include "meshfit/fit/fit_input.h"
#include "meshfit/fit/parametrize.h"
#include "meshfit/fit/patch_fitter.h"
#include "meshfit/spline/bspline_curve.h"
#include "meshfit/spline/bspline_surface.h"

namespace meshfit {

//! How a tolerance raises the control points: strips, only the strips through a patch that misses
//! it, each by its worst patch (FitOptions::tolerance); uniform, every strip together by the worst
//! patch of all (the paper's one n for every patch).
enum class Refinement { uniform, strips };
const char* refinement_name(Refinement r);

struct FitOptions {
  int degree = 3;
  //! Control points per side (the same for all patches); with a tolerance, every strip's first count.
  int control_points = 8;
  //! Maximum point-to-surface distance to reach by raising the counts; relative to the bounding-box
  //! diagonal unless `absolute_tolerance`. Unset: fit with `control_points` only. After each fit
  //! (with its corrections) that misses it, the strips `refinement` picks get more control points:
  //! as many more as the convergence order predicts from the ratio of their worst patch's distance
  //! to the tolerance (the worst of all, for uniform), at least one, at most twice as many.
  std::optional<double> tolerance{};
  bool absolute_tolerance = false;
  Refinement refinement = Refinement::strips;
  //! The mesh's vertices below this index are the data (the input's vertices; the rest were added
  //! by cutting the layout's curves through faces): the tolerance is checked at the fit points on
  //! them, not at the extra points between them (face centroids, edge midpoints, cut points),
  //! which lie on the facets that the smooth surface is to stay close to but not copy.
  std::size_t data_vertices = static_cast<std::size_t>(-1);
  //! Highest count per side tried in tolerance mode.
  int max_control_points = 40;
  Parametrization parametrization = Parametrization::harmonic;
  //! Thin-plate weight, scale-free (see PatchFitter): 0 turns fairness off; at most max_smoothing.
  double smoothing = 1e-5;
  //! Past this weight the fit is the fairest surface whatever the data (on the corpus the
  //! deviation stops changing from about 1e6), and near 1e15 the data term is lost in rounding,
  //! so the normal matrix is no longer positive definite.
  static constexpr double max_smoothing = 1e6;
  //! Fairness that follows the data: after the fit (and its corrections), every patch whose surface
  //! comes farther from the mesh between its points (surface_to_mesh's samples) than `bulge_ratio`
  //! times its farthest point does, and farther than `bulge_floor` times the diagonal, gets
  //! `fairness_step` times its thin-plate weight, and the network is fitted again with its
  //! corrections; at most `fairness_rounds` times, keeping the round whose larger direction of the
  //! deviation (surface to mesh, points to surface) is least. 0: one weight for all patches (the
  //! paper's single fit; the default while the corpus verdicts measure one direction only, see
  //! docs/smooth-surfaces.md "Fairness that follows the data").
  int fairness_rounds = 0;
  static constexpr int max_fairness_rounds = 100;
  double bulge_ratio = 2.0;
  double fairness_step = 5.0;
  double bulge_floor = 1e-3;
  //! Parameter corrections (paper Step 2) at most, per n.
  int max_corrections = 20;
  //! Stop correcting when the RMS distance falls by less than this fraction.
  double min_improvement = 1e-3;
  //! Over-relaxation of the parameter correction, in [1, 2]: from the second correction on, each
  //! point's parameters for the refit are its previous ones moved w times the way its projection
  //! moved them (1: the paper's plain correction, the projections themselves). Plain corrections
  //! converge slowly (bunny00 Loop x2: the RMS still falls 1.1 % at the 20th), and extrapolating the
  //! projections' path gets further in the same corrections (docs/performance.md). A relaxed refit
  //! that is no better is redone from the plain projections, and the rest of the corrections are plain.
  double relaxation = 1.0;
  //! A patch with fewer than this many points per control point gets its face centroids, then its
  //! interior edges' midpoints, as extra points (paper §3.1); a curve with fewer than this many per
  //! control point of its side gets its edges' midpoints. Not with a tolerance: the extra points
  //! lie on the facets, and held to them a surface meets a coarse mesh's vertices only by copying
  //! its facets (at many control points); the fit points are then the vertices alone, and a patch
  //! with fewer of them than control points gets the thin-plate weight of as many points as it
  //! has control points (PatchFitter's min_weight_points 1), so that the fairest surface through
  //! them is what fills it.
  double min_points_per_control_point = 2.0;
  //! Projection (parameter correction and error measurement). Newton stops when a step moves the
  //! parameter by less than 1e-9 of the domain: the distance is then exact to second order (its
  //! error ~1e-18 of the patch size), and the last one or two iterations of 1e-13 are saved. A
  //! step below 1e-5 of the domain ends the iteration (the next step would be ~1e-10), its point
  //! the quadratic Taylor model of the derivatives in hand (ClosestPointOptions::final_step): later
  //! corrections mostly move a point by one such step, so ending there saves most of their
  //! evaluations. The model's point differs from the evaluated one by at most |D^3 S| |step|^3 / 6,
  //! far below the tolerances a fit is measured to.
  ClosestPointOptions projection{.parameter_tolerance = 1e-9, .final_step = 1e-5};
  //! Across curves the mesh is smooth along (continuity.h): g1 adds the G1 conditions to the least
  //! squares as a penalty; c0 fits positions only (shared control points, the paper's fit).
  Continuity continuity = Continuity::g1;
  //! A curve more than half of whose mesh edges are sharper than this (degrees, the angle between
  //! the faces' normals) is a crease: it stays C0.
  double crease_angle = 45;
  //! The G1 penalty's weight relative to the data term of the curve's two patches (continuity.h's
  //! g1_penalty with this times the two patches' point count): large, so that the conditions hold
  //! to a small fraction of a degree.
  double g1_weight = 1e4;
  //! When set, called from the calling thread with the fraction in [0, 1] of the parameter
  //! corrections allowed at the current n that are done (for progress displays); it does not
  //! change the result.
  std::function<void(double)> progress{};
  //! When set, polled between and inside the solves (core/cancel.h): once it is true the fit
  //! throws Cancelled at its next check. It does not change the result of a fit that ends.
  const std::atomic<bool>* cancel = nullptr;
};

//! The fitted network: one surface per patch on [0,1]^2 (fit_input.h's domain convention) and the
//! shared unknowns they were made from: patches[p].control_points()[a] == unknowns[map.patch[p][a]],
//! so neighbours' boundary control points are bitwise equal.
struct PatchNetwork {
  std::vector<BSplineSurface> patches;
  ControlPointMap map;
  std::vector<Vec3> unknowns;
  //! Curve c as a B-spline from its start corner to its end corner: the common boundary of its patches.
  //! \pre curve c is a side of some patch (map.curve[c] not empty).
  BSplineCurve curve(std::size_t c) const;
};

//! Curves held at given control points instead of fitted (e.g. the boundary of a part of a network
//! that is refitted while the rest stays): control_points[c], for a curve id c of the FitInput,
//! empty (fitted) or the curve's n control points from its start corner to its end corner, n the
//! FitOptions::control_points. Those unknowns (the curve's interior control points and both corners)
//! are held at exactly these values, so the result's control points on the curve are bitwise them
//! (and C0 with surfaces made from them stays exact); everything else is fitted as usual. Points on a
//! fixed curve are measured (and reported) like the others but do not move the solution.
struct FixedCurves {
  std::vector<std::vector<Vec3>> control_points;
  bool empty() const {
    for (const auto& c : control_points)
      if (!c.empty()) return false;
    return true;
  }
};

struct PatchFitReport {
  //! Patch points plus the points on its 4 sides, its 4 corners included.
  std::size_t n_points = 0;
  double max_distance = 0;      //!< point to surface (closest point), absolute
  double rms_distance = 0;
  //! The largest distance of those of its points that are at data vertices (FitOptions::data_vertices).
  double data_max_distance = 0;
  //! The patch points alone (inside the patch, not on a side).
  std::size_t n_inner_points = 0;
  double inner_max_distance = 0, inner_rms_distance = 0;
  std::size_t flipped_faces = 0;  //!< of the initial parametrization (0: one-to-one)
  //! The initial parametrization's method: coons or harmonic (FitOptions::parametrization
  //! automatic picks one per patch).
  Parametrization parametrization = Parametrization::harmonic;
  //! Faces the Coons map folded when it was tried (coons, automatic; else 0): with automatic, a
  //! positive count is why the patch got the harmonic map.
  std::size_t coons_flipped_faces = 0;
  //! Its thin-plate weight over FitOptions::smoothing's (1 unless the fairness rounds raised it).
  double fairness_scale = 1.0;
  //! Its surface's farthest sample from the mesh (surface_to_mesh), at the final n; 0 without
  //! fairness rounds.
  double surface_to_mesh_max = 0;
};

//! A curve's points (FitPoints: its chain's interior vertices and edge midpoints, not its corners)
//! and its two corner points, as distances to the network's curve.
struct CurveFitReport {
  std::size_t n_points = 0;  //!< without the corners
  double max_distance = 0, rms_distance = 0;
  double start_distance = 0, end_distance = 0;  //!< of the start and end corner's vertex
};

struct FitReport {
  int control_points = 0;  //!< the final largest count of any patch side (n, when uniform)
  bool uniform = true;     //!< every patch has the same count in both directions
  std::size_t strips = 0;  //!< of the quad layout (control_point_map.h)
  int degree = 3;
  Parametrization parametrization = Parametrization::harmonic;  //!< as asked (per patch: patches[p])
  int corrections = 0;     //!< parameter corrections at the final n
  double relaxation = 1.0;  //!< FitOptions::relaxation as asked
  //! Relaxed refits that were no better and redone from the plain projections (at most one per n;
  //! the corrections after it are plain), at the final n.
  int relaxation_retries = 0;
  double diagonal = 0;     //!< bounding-box diagonal of the mesh
  double max_distance = 0;  //!< over all points, absolute
  double rms_distance = 0;
  //! Over the points at data vertices (FitOptions::data_vertices): what a tolerance is checked against.
  double data_max_distance = 0;
  double max_relative() const { return diagonal > 0 ? max_distance / diagonal : 0.0; }
  double rms_relative() const { return diagonal > 0 ? rms_distance / diagonal : 0.0; }
  std::optional<double> tolerance;  //!< absolute tolerance, when one was asked for
  bool tolerance_met = true;        //!< false when the tolerance was not met by max_control_points
  //! Largest distance between a patch's boundary along a curve and the network's curve (so between
  //! the two patches of a shared curve), at the curve points' parameters and 33 uniform samples:
  //! each patch's boundary is its boundary row or column of control points as a curve
  //! (BSplineSurface::boundary_curve, which the surface reproduces bitwise on that side), taken in
  //! the curve's own direction. The shared control points are bitwise equal, so this is exactly 0;
  //! anything else is a bug.
  double c0_gap = 0;
  std::size_t flipped_faces = 0;   //!< over all patches
  //! Patches whose Coons map folded so that automatic used the harmonic map instead.
  std::size_t harmonic_fallbacks = 0;
  std::size_t n_points = 0;
  std::size_t n_unknowns = 0;
  std::vector<double> rms_history;  //!< RMS after the first solve and after each correction (final n)
  std::vector<int> tried_control_points;  //!< per fit tried, its largest count per side
  std::vector<PatchFitReport> patches;
  //! Per curve id of the input (all zero for an unused id). Every point is in exactly one of:
  //! a patch's inner points, a curve's points, a corner (several curves report the same corner).
  std::vector<CurveFitReport> curves;
  //! Normal jumps along the shared curves (measure_continuity), smooth and crease curves apart.
  ContinuityReport continuity;
  //! The fairness rounds at the final n (FitOptions::fairness_rounds): how many refits were made,
  //! which was kept (0: the plain fit), and how many patches got a raised weight in the kept one.
  struct Fairness {
    int rounds = 0, kept = 0;
    std::size_t raised_patches = 0;
  } fairness;
  struct Seconds {
    double parametrization = 0, assembly = 0, solve = 0, projection = 0, total = 0;
  } seconds;
};

struct FitResult {
  PatchNetwork network;
  FitReport report;
};

//! Fits every patch of `input` on `mesh`, the curves in `fixed` held at their control points.
//! A tolerance raises n, which fixed curves (of n = control_points control points) cannot follow:
//! fixed curves need a fit without a tolerance.
//! \throw InvalidInputError for an invalid input (validate_fit_input) or options (degree < 1,
//!        control_points < degree + 1, negative smoothing or tolerance), or fixed curves that are
//!        not control_points points each, not on a used curve id, not finite, given with a
//!        tolerance, or that disagree at a shared corner; TopologyError when a patch is not enclosed
//!        by its sides; SolverError when the least squares cannot be solved; Cancelled when
//!        options.cancel was set.
FitResult fit_patches(const SurfaceMesh& mesh, const FitInput& input, const FitOptions& options = {},
                      const FixedCurves& fixed = {});

//! The network of the unknowns: patch p's control points unknowns[map.patch[p][a]].
//! \pre unknowns.size() == map.n_unknowns
PatchNetwork make_patch_network(ControlPointMap map, std::vector<Vec3> unknowns);

//! Sets each patch's n_points, max_distance and rms_distance of report.patches from its inner points
//! and its 4 sides' report.curves (each side with its first corner, so the 4 corners once).
//! \pre report.patches.size() == input.n_patches(), report.curves.size() == input.n_curves()
void summarize_patch_reports(const FitInput& input, FitReport& report);

//! The length of the diagonal of the mesh's bounding box (FitReport::diagonal); 0 for no vertices.
double bounding_box_diagonal(const SurfaceMesh& mesh);

//! Sets report.n_points, max_distance and rms_distance from its parts: every patch's inner points
//! and every used curve's points and corners (a corner once however many curves end there).
//! \pre report.patches.size() == input.n_patches(), report.curves.size() == input.n_curves()
void summarize_fit_totals(const FitInput& input, FitReport& report);

//! FitReport::c0_gap of `network` on `input`: each side's boundary curve (in the curve's direction)
//! against the network's curve at 33 uniform parameters and, when given, curve_t[c]'s parameters.
double network_c0_gap(const PatchNetwork& network, const FitInput& input, const std::vector<std::vector<double>>& curve_t = {});

//! Fitting points for the control points of `map` from the patches' parametrizations (see FitPoints
//! and FitOptions::min_points_per_control_point). `params[p]` is patch p's. Points at vertices
//! below `data_vertices` are data points (FitPoints::patch_data, curve_data).
FitPoints make_fit_points(const SurfaceMesh& mesh, const FitInput& input, const std::vector<PatchParametrization>& params,
                          const ControlPointMap& map, double min_points_per_control_point,
                          std::size_t data_vertices = static_cast<std::size_t>(-1));

}  // namespace meshfit

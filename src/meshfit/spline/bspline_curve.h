#pragma once
//! \file
//! Clamped B-spline curves in 3D: evaluation of points and derivatives, closest point.

#include <span>
#include <vector>

#include "meshfit/core/types.h"

namespace meshfit {

//! C(u) = sum_i N_{i,p}(u) control_points[i] on the domain [u_min, u_max] = [knots[p], knots[n]].
//! Invariants: knots is valid for the degree (validate_knot_vector) and clamped, so C(u_min) is
//! exactly control_points.front() and C(u_max) exactly control_points.back();
//! knots.size() == control_points.size() + degree + 1.
class BSplineCurve {
 public:
  //! \throw InvalidInputError when the knot vector is invalid for the degree and the number of
  //!        control points, is not clamped, or a control point is not finite.
  BSplineCurve(int degree, std::vector<double> knots, std::vector<Vec3> control_points);
  //! The curve on the clamped uniform knot vector on [0,1] (clamped_uniform_knots).
  //! \throw InvalidInputError as the constructor.
  static BSplineCurve clamped_uniform(int degree, std::vector<Vec3> control_points);

  int degree() const { return degree_; }
  const std::vector<double>& knots() const { return knots_; }
  //! control_points.size() == n_control_points()
  const std::vector<Vec3>& control_points() const { return control_points_; }
  int n_control_points() const { return static_cast<int>(control_points_.size()); }
  double u_min() const { return knots_[static_cast<std::size_t>(degree_)]; }
  double u_max() const { return knots_[control_points_.size()]; }

  //! C(u), with u clamped to the domain. Allocation-free.
  Vec3 evaluate(double u) const;
  //! derivatives[k] = d^k C / du^k at u (clamped to the domain), k = 0..order; one-sided at knots
  //! where the curve is only C^(k-1) (taken from the span find_span picks). Allocation-free.
  //! \pre derivatives.size() >= order + 1, order >= 0
  void evaluate_derivatives(double u, int order, std::span<Vec3> derivatives) const;

 private:
  int degree_;
  std::vector<double> knots_;
  std::vector<Vec3> control_points_;
};

//! How closest-point queries search (curves and surfaces).
struct ClosestPointOptions {
  //! Curves' start search: samples per knot span (end points included). (Surfaces' SurfaceProjector
  //! searches by branch and bound instead.)
  int samples_per_span = 4;
  //! Curves: the best this many local minima of the samples are refined by Newton; the nearest wins.
  int candidates = 3;
  //! Newton iterations per candidate.
  int max_iterations = 50;
  //! Stop when a Newton step moves the parameter by less than this fraction of the domain.
  double parameter_tolerance = 1e-13;
  //! Surfaces: a Newton step that moves each parameter by at most this fraction of the domain ends
  //! the iteration: Newton converges quadratically, so the step after it would be of the order of
  //! this step's square times the surface's second-to-first derivative ratio, below the tolerance
  //! for small enough values. Inside the domain its point and distance are those of the quadratic
  //! Taylor model at the step's start (no evaluation; off S(u, v) by at most |D^3 S| |step|^3 / 6);
  //! a step clamped to the domain, or along another model than Newton's, is taken with the point
  //! alone and kept when it does not move the point away. 0: every step is checked by the next one
  //! (the default).
  double final_step = 0.0;
  bool operator==(const ClosestPointOptions&) const = default;
};

struct CurveClosestPoint {
  double u = 0.0;      //!< in [u_min, u_max]
  Vec3 point;          //!< C(u)
  double distance = 0.0;  //!< |query - C(u)|
};

//! Point of the curve nearest to `query`: the samples' best local minima refined by a safeguarded
//! Newton iteration on |C(u) - query|^2 (Newton step where the second derivative is positive,
//! Gauss-Newton step otherwise, halved until the distance does not grow), clamped to the domain.
//! At an interior result the residual query - C(u) is orthogonal to C'(u).
CurveClosestPoint closest_point(const BSplineCurve& curve, const Vec3& query, const ClosestPointOptions& options = {});

//! The same Newton iteration from a given start parameter only (for parameter correction, where
//! the previous parameter is a good start). Finds the local minimum nearest the start.
CurveClosestPoint refine_closest_point(const BSplineCurve& curve, const Vec3& query, double u_start,
                                       const ClosestPointOptions& options = {});

}  // namespace meshfit

#pragma once
//! \file
//! Tensor-product clamped B-spline surfaces: evaluation of points, partial derivatives and
//! normals, iso-curves and boundary curves, closest point.

#include <array>
#include <memory>
#include <span>
#include <vector>

#include "meshfit/core/types.h"
#include "meshfit/spline/bspline_curve.h"

namespace meshfit {

//! Point and partial derivatives up to second order at (u, v).
struct SurfaceDerivatives {
  Vec3 s;     //!< S(u, v)
  Vec3 s_u;   //!< dS/du
  Vec3 s_v;   //!< dS/dv
  Vec3 s_uu;  //!< d2S/du2
  Vec3 s_uv;  //!< d2S/dudv
  Vec3 s_vv;  //!< d2S/dv2
};

//! The four boundary curves of the domain [u_min, u_max] x [v_min, v_max].
enum class SurfaceBoundary {
  u_min,  //!< S(u_min, v), runs along v: control points (0, j), j = 0..n_v-1
  u_max,  //!< S(u_max, v), runs along v: control points (n_u-1, j)
  v_min,  //!< S(u, v_min), runs along u: control points (i, 0), i = 0..n_u-1
  v_max,  //!< S(u, v_max), runs along u: control points (i, n_v-1)
};

//! S(u, v) = sum_i sum_j N_{i,p_u}(u) N_{j,p_v}(v) P_ij on [u_min, u_max] x [v_min, v_max].
//! Control grid: n_u by n_v, row-major with i along u and j along v:
//! P_ij == control_points[i * n_v + j], control_points.size() == n_u * n_v,
//! knots_u.size() == n_u + p_u + 1, knots_v.size() == n_v + p_v + 1.
//! Invariants: both knot vectors valid and clamped, so the corners are exactly the corner control
//! points and each boundary is exactly the curve of its boundary row or column (boundary_curve),
//! evaluated bitwise equal. Neighbouring patches that share those control points therefore meet
//! exactly (C0).
class BSplineSurface {
 public:
  //! \throw InvalidInputError when a knot vector is invalid for its degree and control point
  //!        count or not clamped, control_points.size() != n_u * n_v, or a control point is not finite.
  BSplineSurface(int degree_u, int degree_v, std::vector<double> knots_u, std::vector<double> knots_v,
                 std::vector<Vec3> control_points);
  //! Degree p in both directions, clamped uniform knots on [0,1] (clamped_uniform_knots).
  //! \pre control_points row-major n_u by n_v as above.
  //! \throw InvalidInputError as the constructor.
  static BSplineSurface clamped_uniform(int degree, int n_u, int n_v, std::vector<Vec3> control_points);

  int degree_u() const { return degree_u_; }
  int degree_v() const { return degree_v_; }
  const std::vector<double>& knots_u() const { return knots_u_; }
  const std::vector<double>& knots_v() const { return knots_v_; }
  int n_u() const { return n_u_; }
  int n_v() const { return n_v_; }
  //! control_points.size() == n_u * n_v, row-major: P_ij at i * n_v + j.
  const std::vector<Vec3>& control_points() const { return control_points_; }
  const Vec3& control_point(int i, int j) const { return control_points_[index(i, j)]; }
  Vec3& control_point(int i, int j) { return control_points_[index(i, j)]; }
  double u_min() const { return knots_u_[static_cast<std::size_t>(degree_u_)]; }
  double u_max() const { return knots_u_[static_cast<std::size_t>(n_u_)]; }
  double v_min() const { return knots_v_[static_cast<std::size_t>(degree_v_)]; }
  double v_max() const { return knots_v_[static_cast<std::size_t>(n_v_)]; }

  //! S(u, v), with (u, v) clamped to the domain. Allocation-free.
  Vec3 evaluate(double u, double v) const;
  //! S and its first and second partial derivatives at (u, v) (clamped to the domain). Allocation-free.
  SurfaceDerivatives evaluate_derivatives(double u, double v) const;
  //! All partial derivatives up to total order `order` (A3.6):
  //! derivatives[k * (order + 1) + l] = d^(k+l) S / du^k dv^l for k + l <= order, zero otherwise.
  //! Row-major (order + 1) by (order + 1). Allocation-free.
  //! \pre order >= 0, derivatives.size() >= (order + 1)^2
  void evaluate_derivatives(double u, double v, int order, std::span<Vec3> derivatives) const;
  //! Unit normal S_u x S_v / |S_u x S_v|. Where that cross product vanishes (a collapsed edge or
  //! corner), the normal at a point moved slightly into the domain; zero if that vanishes too.
  Vec3 normal(double u, double v) const;

  //! The curve S(u, .) along v at fixed u (clamped to the domain); its control points are the
  //! columns of the grid blended by the u basis. At u_min / u_max, exactly boundary_curve.
  BSplineCurve iso_curve_u(double u) const;
  //! The curve S(., v) along u at fixed v; at v_min / v_max, exactly boundary_curve.
  BSplineCurve iso_curve_v(double v) const;
  //! The boundary row or column of control points as a curve (see SurfaceBoundary), copied
  //! bitwise; it evaluates bitwise equal to the surface on that boundary.
  BSplineCurve boundary_curve(SurfaceBoundary side) const;

 private:
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(i) * static_cast<std::size_t>(n_v_) + static_cast<std::size_t>(j); }

  int degree_u_;
  int degree_v_;
  std::vector<double> knots_u_;
  std::vector<double> knots_v_;
  int n_u_;
  int n_v_;
  std::vector<Vec3> control_points_;
};

struct SurfaceClosestPoint {
  double u = 0.0;         //!< in [u_min, u_max]
  double v = 0.0;         //!< in [v_min, v_max]
  Vec3 point;             //!< S(u, v) (to ClosestPointOptions::final_step's model error)
  double distance = 0.0;  //!< |query - point|
};

class UniformSurface;

//! Closest-point queries against one surface: a branch and bound over its polynomial pieces, so
//! the answer is the global minimum of the distance, on folded surfaces too.
//!
//! The surface is split once into its Bezier pieces, one per knot span (knot insertion). A piece
//! lies in the convex hull of its control points, so the distance to a box around them (oriented
//! along the piece's own u, v and normal directions) bounds the piece's distance from below. A
//! query visits the pieces nearest box first, and stops at the first one whose box is no nearer
//! than the best point found. A visited piece on which the squared distance is provably convex
//! (a bound from its derivatives' control points: the Gauss-Newton part of the Hessian outweighs
//! the residual times the second derivatives) has exactly one minimum there, which Newton bound to
//! the piece finds; any other piece is split into four (de Casteljau) and its children queued,
//! the first such piece also starting a free Newton descent from its centre for an early bound.
//! Splitting stops 12 levels below a knot span (or at 4,096 pieces per query), where a piece is
//! solved by bound Newton without the convexity proof. From near the surface (a mesh vertex and
//! its fitted patch) only the pieces around the foot point are visited, and usually each is
//! convex at once.
//!
//! `options.max_iterations` and `parameter_tolerance` are Newton's; `samples_per_span` and
//! `candidates` are not used (they belong to the curve's closest_point).
//! Holds a reference: the surface must outlive the projector and not change while it is used.
//! Thread-safe: queries may run concurrently.
class SurfaceProjector {
 public:
  explicit SurfaceProjector(const BSplineSurface& surface, const ClosestPointOptions& options = {});
  SurfaceClosestPoint closest_point(const Vec3& query) const;

 private:
  //! An oriented box: the points x with lo[k] <= axis[k].dot(x) <= hi[k] (orthonormal axes).
  struct Box {
    std::array<Vec3, 3> axis;
    std::array<double, 3> lo, hi;
    double squared_distance(const Vec3& x) const;
  };
  //! The box of a piece's (p_u + 1) x (p_v + 1) control points (row-major, i along u), inflated by margin_.
  Box piece_box(const Vec3* points) const;
  //! Descent from (u, v) over the domain, or bound to the rectangle `bounds` (u0, u1, v0, v1) when
  //! given: in the faster power form when the knots are uniform, the point then evaluated exactly.
  SurfaceClosestPoint descend(const Vec3& query, double u, double v, const double* bounds) const;

  const BSplineSurface* surface_;
  ClosestPointOptions options_;
  std::shared_ptr<const UniformSurface> uniform_;  //!< when the knots are clamped uniform
  int pu_ = 0, pv_ = 0;
  std::size_t spans_u_ = 0, spans_v_ = 0;
  std::vector<double> breaks_u_, breaks_v_;  //!< the spans' ends: spans_u_ + 1, spans_v_ + 1
  //! The Bezier control points of the span pieces: piece (a, b)'s (p_u + 1) x (p_v + 1) points,
  //! row-major along u, at (a * spans_v_ + b) (p_u + 1) (p_v + 1).
  std::vector<Vec3> bezier_;
  std::vector<Box> boxes_;  //!< per span piece, a * spans_v_ + b
  double margin_ = 0;       //!< rounding margin of the boxes, from the net's size
};

//! Point of the surface nearest to `query` (a SurfaceProjector for one query: prefer the class
//! for many queries on one surface).
SurfaceClosestPoint closest_point(const BSplineSurface& surface, const Vec3& query,
                                  const ClosestPointOptions& options = {});

//! Newton iteration on |S(u, v) - query|^2 from (u_start, v_start), bound-constrained to the
//! domain: a parameter at a bound whose gradient points outward is held there and the other is
//! solved alone (so points beyond an edge land on the edge, beyond a corner on the corner).
//! Safeguard: the Newton step where the Hessian is positive definite, else the Gauss-Newton step,
//! else a gradient step; each halved until the distance does not grow.
//! At the result, the residual query - S is orthogonal to S_u (S_v) unless u (v) is at a bound.
SurfaceClosestPoint refine_closest_point(const BSplineSurface& surface, const Vec3& query, double u_start,
                                         double v_start, const ClosestPointOptions& options = {});

}  // namespace meshfit

#pragma once
//! \file
//! The clamped uniform basis on [0,1] tabulated per knot span, for the hot loops of fitting
//! (assembly of the normal equations, parameter correction): the span of a parameter in O(1) and
//! the basis functions and their derivatives by Horner's rule, without a division. Agrees with
//! basis_functions / basis_derivatives to rounding, not bitwise: the exact evaluation of a surface
//! (and its bitwise boundary curves) stays BSplineSurface's.

#include <span>
#include <vector>

#include "meshfit/core/types.h"
#include "meshfit/spline/bspline_curve.h"
#include "meshfit/spline/bspline_surface.h"

namespace meshfit {

//! The basis of clamped_uniform_knots(degree, n) as, per span, p + 1 polynomials of degree p in the
//! span's local parameter t = u (n - p) - span index, t in [0,1]: their Taylor coefficients at the
//! span's start (from basis_derivatives), one table per derivative order 0..max_order.
class UniformBasis {
 public:
  //! \throw InvalidInputError as clamped_uniform_knots (degree < 1, > max_spline_degree, n < degree + 1),
  //!        or when max_order is not in 0..degree.
  UniformBasis(int degree, int n, int max_order = 2);

  int degree() const { return p_; }
  int n() const { return n_; }
  int max_order() const { return max_order_; }

  //! out[k * (p + 1) + j] = d^k/du^k N_{first + j}(u) for k = 0..order, j = 0..p, with u clamped to
  //! [0,1]; returns `first`, the index of the first non-zero function (find_span - p).
  //! \pre 0 <= order <= max_order(), out.size() >= (order + 1) * (p + 1)
  //! With FixedDegree > 0 the degree is taken as that constant, so that the loops unroll.
  //! \pre FixedDegree is 0 or degree()
  template <int FixedDegree = 0>
  int evaluate(double u, int order, std::span<double> out) const {
    double t;
    const int q = locate(u, t);
    const int p = FixedDegree > 0 ? FixedDegree : p_, p1 = p + 1;
    for (int k = 0; k <= order; ++k) {
      const double* c = coefficients_.data() + (static_cast<std::size_t>(k) * static_cast<std::size_t>(spans_) +
                                                static_cast<std::size_t>(q)) * static_cast<std::size_t>(p1 * p1);
      double* o = out.data() + k * p1;
      for (int j = 0; j < p1; ++j, c += p1) {
        double v = c[p];
        for (int i = p - 1; i >= 0; --i) v = v * t + c[i];
        o[j] = v;
      }
    }
    return q;
  }

  //! The span q of u clamped to [0,1] (the last span holds u = 1), and t, u's local parameter in it.
  int locate(double u, double& t) const {
    const double x = (u > 0.0 ? (u < 1.0 ? u : 1.0) : 0.0) * spans_;
    int q = static_cast<int>(x);
    if (q > spans_ - 1) q = spans_ - 1;
    t = x - q;
    return q;
  }

  //! Span q's table of order 0: element j * (p + 1) + i is the coefficient of t^i in N_(q + j).
  //! \pre 0 <= q < n - p
  std::span<const double> power_coefficients(int q) const {
    const auto block = static_cast<std::size_t>((p_ + 1) * (p_ + 1));
    return {coefficients_.data() + static_cast<std::size_t>(q) * block, block};
  }

 private:
  int p_;
  int n_;
  int spans_;  //!< n - p
  int max_order_;
  //! [order][span][function j][power i], the order-k table already differentiated and scaled by spans^k.
  std::vector<double> coefficients_;
};

//! A surface on clamped uniform knots in power form per knot cell: on cell (a, b) with local
//! parameters s = u m_u - a, t = v m_v - b in [0,1] (m = n - degree spans),
//! S = sum_(k,l) coefficient(a, b)[k][l] s^k t^l, from UniformBasis's Taylor tables.
class UniformSurface {
 public:
  //! \throw InvalidInputError when the surface's knot vectors are not clamped_uniform_knots of its
  //!        degrees and control point counts.
  explicit UniformSurface(const BSplineSurface& surface);

  double u_min() const { return 0.0; }
  double u_max() const { return 1.0; }
  double v_min() const { return 0.0; }
  double v_max() const { return 1.0; }
  //! S(u, v), (u, v) clamped to [0,1]^2.
  Vec3 evaluate(double u, double v) const;
  //! S and its first and second partial derivatives at (u, v), clamped to [0,1]^2.
  SurfaceDerivatives evaluate_derivatives(double u, double v) const;

 private:
  int pu_, pv_, mu_, mv_;
  //! Per cell (a * mv_ + b), (pu_ + 1) by (pv_ + 1) coefficients, row k (power of s) major; each
  //! padded to four doubles with a zero, so that Horner's rule runs in two-double vector operations.
  std::vector<Eigen::Vector4d> coefficients_;
  //! The cell of (u, v), clamped to the domain, and the local parameters.
  const Eigen::Vector4d* cell(double u, double v, double& s, double& t) const {
    const double x = (u > 0.0 ? (u < 1.0 ? u : 1.0) : 0.0) * mu_;
    const double y = (v > 0.0 ? (v < 1.0 ? v : 1.0) : 0.0) * mv_;
    const int a = static_cast<int>(x) < mu_ - 1 ? static_cast<int>(x) : mu_ - 1;
    const int b = static_cast<int>(y) < mv_ - 1 ? static_cast<int>(y) : mv_ - 1;
    s = x - a;
    t = y - b;
    return coefficients_.data() + static_cast<std::ptrdiff_t>((a * mv_ + b) * (pu_ + 1) * (pv_ + 1));
  }
};

//! refine_closest_point (bspline_surface.h) on a UniformSurface: the same safeguarded, bound-constrained
//! Newton iteration, faster; results agree to rounding.
SurfaceClosestPoint refine_closest_point(const UniformSurface& surface, const Vec3& query, double u_start,
                                         double v_start, const ClosestPointOptions& options = {});

}  // namespace meshfit

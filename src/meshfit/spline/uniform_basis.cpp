#include "meshfit/spline/uniform_basis.h"

#include <algorithm>
#include <array>
#include <sstream>

#include "meshfit/core/error.h"
#include "meshfit/spline/basis.h"
#include "meshfit/spline/knot_vector.h"
#include "meshfit/spline/surface_newton.h"

namespace meshfit {

UniformBasis::UniformBasis(int degree, int n, int max_order) : p_(degree), n_(n), spans_(n - degree), max_order_(max_order) {
  const std::vector<double> knots = clamped_uniform_knots(degree, n);
  if (max_order < 0 || max_order > degree) {
    std::ostringstream m;
    m << "uniform basis: derivative order " << max_order << " is not in 0.." << degree;
    throw InvalidInputError(m.str());
  }
  const int p1 = p_ + 1;
  const auto block = static_cast<std::size_t>(p1 * p1);
  coefficients_.assign(static_cast<std::size_t>(max_order + 1) * static_cast<std::size_t>(spans_) * block, 0.0);
  std::vector<double> ders(block);
  for (int q = 0; q < spans_; ++q) {
    // Taylor coefficients at the span's start in t: N_j(u0 + t h) = sum_i N_j^(i)(u0) h^i / i! t^i.
    const int span = q + p_;
    basis_derivatives(knots, p_, span, knots[static_cast<std::size_t>(span)], p_, ders);
    const double h = 1.0 / spans_;
    std::vector<double> taylor(block);  // [j][i]
    for (int j = 0; j < p1; ++j) {
      double scale = 1.0;  // h^i / i!
      for (int i = 0; i < p1; ++i) {
        taylor[static_cast<std::size_t>(j * p1 + i)] = ders[static_cast<std::size_t>(i * p1 + j)] * scale;
        scale *= h / (i + 1);
      }
    }
    // Order k: d^k/du^k = spans^k d^k/dt^k; the coefficient of t^i is c_(i+k) (i+k)! / i!.
    for (int k = 0; k <= max_order; ++k) {
      double* out = coefficients_.data() + (static_cast<std::size_t>(k) * static_cast<std::size_t>(spans_) + static_cast<std::size_t>(q)) * block;
      double spans_k = 1.0;
      for (int r = 0; r < k; ++r) spans_k *= spans_;
      for (int j = 0; j < p1; ++j)
        for (int i = 0; i + k < p1; ++i) {
          double falling = 1.0;
          for (int r = 1; r <= k; ++r) falling *= i + r;
          out[j * p1 + i] = taylor[static_cast<std::size_t>(j * p1 + i + k)] * falling * spans_k;
        }
    }
  }
}

namespace {

UniformBasis surface_basis(const std::vector<double>& knots, int degree, int n, const char* direction) {
  if (knots != clamped_uniform_knots(degree, n)) {
    std::ostringstream m;
    m << "uniform surface: the " << direction << " knot vector is not the clamped uniform one";
    throw InvalidInputError(m.str());
  }
  return UniformBasis(degree, n, 0);  // the power form needs only the values' coefficients
}

}  // namespace

UniformSurface::UniformSurface(const BSplineSurface& surface)
    : pu_(surface.degree_u()), pv_(surface.degree_v()), mu_(surface.n_u() - pu_), mv_(surface.n_v() - pv_) {
  const UniformBasis bu = surface_basis(surface.knots_u(), pu_, surface.n_u(), "u");
  const UniformBasis bv = surface_basis(surface.knots_v(), pv_, surface.n_v(), "v");
  const int su = pu_ + 1, sv = pv_ + 1, nv = surface.n_v();
  coefficients_.assign(static_cast<std::size_t>(mu_ * mv_ * su * sv), Eigen::Vector4d::Zero());
  // Cell (a, b): coefficient [k][m] = sum_l cv[l][m] sum_j cu[j][k] P(a + j, b + l), cu[j][k] the
  // coefficient of s^k in N_(a + j) on span a. The inner sums (row a's power form along u of every
  // control point column) are shared by the row's cells: (su + mv sv) su nv instead of
  // mv su^2 sv^2 products a row (on an 8 x 8 cubic net, 2.8 times fewer).
  std::vector<Eigen::Vector4d> row(static_cast<std::size_t>(su * nv));  // [k][column]
  for (int a = 0; a < mu_; ++a) {
    const std::span<const double> cu = bu.power_coefficients(a);
    std::fill(row.begin(), row.end(), Eigen::Vector4d::Zero());
    for (int j = 0; j < su; ++j)
      for (int c = 0; c < nv; ++c) {
        const Vec3& c3 = surface.control_point(a + j, c);
        const Eigen::Vector4d cp(c3.x(), c3.y(), c3.z(), 0.0);
        for (int k = 0; k < su; ++k) row[static_cast<std::size_t>(k * nv + c)] += cu[static_cast<std::size_t>(j * su + k)] * cp;
      }
    for (int b = 0; b < mv_; ++b) {
      const std::span<const double> cv = bv.power_coefficients(b);
      Eigen::Vector4d* out = coefficients_.data() + static_cast<std::ptrdiff_t>((a * mv_ + b) * su * sv);
      for (int k = 0; k < su; ++k)
        for (int l = 0; l < sv; ++l) {
          const Eigen::Vector4d& r = row[static_cast<std::size_t>(k * nv + b + l)];
          for (int m = 0; m < sv; ++m) out[k * sv + m] += cv[static_cast<std::size_t>(l * sv + m)] * r;
        }
    }
  }
}

namespace {

// Horner evaluation of one cell, the degrees fixed at compile time (> 0) or given (0); in padded
// four-double vectors (the fourth stays 0), each operation the same per coordinate as with Vec3.
// The first steps, whose terms are still zero, are written without them (the compiler may not drop
// a product with 0.0); the results are those of the full steps on finite values.
template <int FixedU, int FixedV>
Vec3 cell_point(const Eigen::Vector4d* c, int pu_run, int pv_run, double s, double t) {
  using V = Eigen::Vector4d;
  const int pu = FixedU > 0 ? FixedU : pu_run, pv = FixedV > 0 ? FixedV : pv_run, sv = pv + 1;
  V point = V::Zero();  // set from the first row (k == pu) without a product with it
#pragma GCC unroll 16
  for (int k = pu; k >= 0; --k) {
    const V* row = c + k * sv;
    V r = row[pv];
#pragma GCC unroll 16
    for (int l = pv - 1; l >= 0; --l) r = r * t + row[l];
    point = k == pu ? r : V(point * s + r);
  }
  return point.head<3>();
}

template <int FixedU, int FixedV>
SurfaceDerivatives cell_derivatives(const Eigen::Vector4d* c, int pu_run, int pv_run, double s, double t, double mu, double mv) {
  using V = Eigen::Vector4d;
  const int pu = FixedU > 0 ? FixedU : pu_run, pv = FixedV > 0 ? FixedV : pv_run, sv = pv + 1;
  // Horner in t for each power of s (value, first and second derivative), then in s.
  V p0 = V::Zero(), p1 = V::Zero(), p2 = V::Zero();  // sum_k R_k s^k, its d/ds, d2/ds2
  V q0 = V::Zero(), q1 = V::Zero();                  // sum_k R'_k s^k, its d/ds
  V w0 = V::Zero();                                  // sum_k R''_k s^k
#pragma GCC unroll 16
  for (int k = pu; k >= 0; --k) {
    const V* row = c + k * sv;
    V r = row[pv], dr = V::Zero(), ddr = V::Zero();
#pragma GCC unroll 16
    for (int l = pv - 1; l >= 0; --l) {
      const int step = pv - 1 - l;
      if (step >= 2) ddr = ddr * t + 2.0 * dr;
      else if (step == 1) ddr = 2.0 * dr;
      dr = step >= 1 ? V(dr * t + r) : r;
      r = r * t + row[l];
    }
    const int sk = pu - k;
    if (sk >= 2) p2 = sk == 2 ? V(2.0 * p1) : V(p2 * s + 2.0 * p1);
    if (sk >= 1) p1 = sk == 1 ? p0 : V(p1 * s + p0), q1 = sk == 1 ? q0 : V(q1 * s + q0);
    p0 = sk == 0 ? r : V(p0 * s + r);
    q0 = sk == 0 ? dr : V(q0 * s + dr);
    w0 = sk == 0 ? ddr : V(w0 * s + ddr);
  }
  return {p0.head<3>(), mu * p1.head<3>(), mv * q0.head<3>(), (mu * mu) * p2.head<3>(), (mu * mv) * q1.head<3>(), (mv * mv) * w0.head<3>()};
}

}  // namespace

Vec3 UniformSurface::evaluate(double u, double v) const {
  double s, t;
  const Eigen::Vector4d* c = cell(u, v, s, t);
  if (pu_ == 3 && pv_ == 3) return cell_point<3, 3>(c, 3, 3, s, t);
  return cell_point<0, 0>(c, pu_, pv_, s, t);
}

SurfaceDerivatives UniformSurface::evaluate_derivatives(double u, double v) const {
  double s, t;
  const Eigen::Vector4d* c = cell(u, v, s, t);
  if (pu_ == 3 && pv_ == 3) return cell_derivatives<3, 3>(c, 3, 3, s, t, mu_, mv_);
  return cell_derivatives<0, 0>(c, pu_, pv_, s, t, mu_, mv_);
}

SurfaceClosestPoint refine_closest_point(const UniformSurface& surface, const Vec3& query, double u_start,
                                         double v_start, const ClosestPointOptions& options) {
  return detail::surface_newton(surface, query, u_start, v_start, options);
}

}  // namespace meshfit
